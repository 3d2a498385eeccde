#include "scene.hpp"

#include "osmesa_context.hpp"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkFloatArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkCellData.h>
#include <vtkPointGaussianMapper.h>
#include <vtkPolyDataMapper.h>
#include <vtkUnsignedCharArray.h>
#include <vtkPolyData.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkWindowToImageFilter.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

namespace gransph::render {
namespace {

// Layout, as fractions of the picture height.
constexpr double title_band = 0.09;  // top
constexpr double bar_band = 0.17;    // bottom: colour bar, its labels and title
constexpr double side_margin = 0.03;
constexpr std::array<double, 3> text_rgb{0.12, 0.12, 0.12};

// A flat, opaque disc of radius ScaleFactor instead of the default gaussian splat.
constexpr const char* disc_shader =
    "//VTK::Color::Impl\n"
    "if (dot(offsetVCVSOutput.xy, offsetVCVSOutput.xy) > 1.0) { discard; }\n";

// 3D (oblique view): a sphere impostor lit by one light from the upper left, in front. The shade
// is 1 where the sphere faces the light (there the colour is the colour map's) and falls to 0.3
// at the rim, which shows each particle's shape and the surface's relief.
constexpr const char* sphere_shader =
    "//VTK::Color::Impl\n"
    "float r2 = dot(offsetVCVSOutput.xy, offsetVCVSOutput.xy);\n"
    "if (r2 > 1.0) { discard; }\n"
    "vec3 n = vec3(offsetVCVSOutput.xy, sqrt(1.0 - r2));\n"
    "float lambert = max(dot(n, normalize(vec3(-0.35, 0.45, 0.82))), 0.0);\n"
    "float shade = 0.3 + 0.7 * lambert;\n"
    "ambientColor *= shade;\n"
    "diffuseColor *= shade;\n";

// 3D (--clip): the material behind the cut layer, faded towards the white background.
constexpr const char* faded_disc_shader =
    "//VTK::Color::Impl\n"
    "if (dot(offsetVCVSOutput.xy, offsetVCVSOutput.xy) > 1.0) { discard; }\n"
    "ambientColor = mix(ambientColor, vec3(1.0), 0.6);\n"
    "diffuseColor = mix(diffuseColor, vec3(1.0), 0.6);\n";

constexpr std::array<double, 3> faint_boundary_rgb{0.55, 0.55, 0.55};
constexpr double faint_boundary_opacity = 0.12;

void flat_colours(vtkActor* actor) {
  vtkProperty* p = actor->GetProperty();
  p->LightingOff();
  p->SetAmbient(1.0);
  p->SetDiffuse(0.0);
  p->SetSpecular(0.0);
}

// DejaVu Sans when installed (Debian's fontconfig pulls it in): VTK's embedded "Arial" draws
// [ ] almost like ( ), which garbles "[-]" and "[m/s]".
constexpr const char* text_font = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

void style_text(vtkTextProperty* tp, double size_px) {
  static const bool have_font = std::filesystem::exists(text_font);
  if (have_font) {
    tp->SetFontFamily(VTK_FONT_FILE);
    tp->SetFontFile(text_font);
  } else {
    tp->SetFontFamilyToArial();
  }
  tp->SetFontSize(static_cast<int>(std::lround(size_px)));
  tp->SetColor(text_rgb[0], text_rgb[1], text_rgb[2]);
  tp->BoldOff();
  tp->ItalicOff();
  tp->ShadowOff();
}

// Colour-bar labels with as many decimals as the range needs (0.00 0.60 1.20 ..., 0 30 60 ...).
std::string label_format(const FieldStyle& f) {
  if (f.log) return "%.2g";  // 0.015 0.06 0.24 0.95 3.8 15
  const double step = (f.max - f.min) / 5;
  const int decimals = step > 0 ? std::clamp(1 - static_cast<int>(std::floor(std::log10(step))), 0, 6) : 2;
  return "%." + std::to_string(decimals) + "f";
}

// The 3D views' caption (top right): where the camera is and which way the axes run.
std::string view_caption(const std::optional<Clip>& clip) {
  if (!clip) return "seen from downslope (+x), the front (+z) and above; x downslope, y up";
  const std::string kept = std::string("material at ") + clip->axis + " <= cut, ";
  if (clip->axis == 'x') return kept + "seen from downslope (+x): z to the left, y up";
  if (clip->axis == 'y') return kept + "seen from above (+y): x to the right, z down";
  return kept + "seen from the front (+z): x to the right, y up";
}

vtkSmartPointer<vtkPointGaussianMapper> disc_mapper(vtkPolyData* data, double radius) {
  auto m = vtkSmartPointer<vtkPointGaussianMapper>::New();
  m->SetInputData(data);
  m->SetScaleFactor(radius);
  m->SetSplatShaderCode(disc_shader);
  m->SetTriangleScale(1.05);  // just enclose the unit disc: fewer fragments than the default 3
  m->EmissiveOff();
  return m;
}

}  // namespace

std::array<double, 4> scene_area(int width, int height) {
  const double h = height;
  return {side_margin * h, width - side_margin * h, bar_band * h, h - title_band * h};
}

View2D fit_view(const std::array<double, 4>& bounds, double disc_radius, int width, int height) {
  double x0 = bounds[0], x1 = bounds[1], y0 = bounds[2], y1 = bounds[3];
  if (!(x0 <= x1 && y0 <= y1)) x0 = y0 = 0, x1 = y1 = 1;  // nothing to frame
  // Margin: the discs' reach plus 4% of the larger extent (never zero).
  const double extent = std::max({x1 - x0, y1 - y0, 4 * disc_radius, 1e-9});
  const double margin = disc_radius + 0.04 * extent;
  x0 -= margin, x1 += margin, y0 -= margin, y1 += margin;

  const std::array<double, 4> area = scene_area(width, height);
  const double s = std::max((x1 - x0) / (area[1] - area[0]), (y1 - y0) / (area[3] - area[2]));
  // The world box centre sits at the scene area's centre.
  const double ax = (area[0] + area[1]) / 2, ay = (area[2] + area[3]) / 2;
  View2D v{width, height, 0, 0, s, area};
  v.centre_x = (x0 + x1) / 2 - (ax - width / 2.0) * s;
  v.centre_y = (y0 + y1) / 2 - (ay - height / 2.0) * s;
  return v;
}

struct Scene::Impl {
  OSMesaContext context;
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  vtkNew<vtkRenderer> renderer;
  // Where the colour bars and the title go: the scene's renderer (2D), or a layer of their own
  // above it (3D: VTK's translucent pass, used for the faint boundary, misplaces the bar's
  // labels onto the bar when they share its renderer).
  vtkRenderer* annotation = renderer;
  vtkNew<vtkRenderer> overlay;
  vtkNew<vtkPolyData> material, boundary;
  vtkNew<vtkActor> boundary_actor;
  std::vector<vtkSmartPointer<vtkActor>> field_actors;
  std::vector<vtkSmartPointer<vtkScalarBarActor>> bars;
  std::vector<vtkSmartPointer<vtkTextActor>> bar_titles;
  vtkNew<vtkTextActor> title;
  vtkNew<vtkWindowToImageFilter> grab;
  vtkNew<vtkPolyData> slip;  // 2D: the slip surfaces' polylines, over the material
  vtkNew<vtkActor> slip_actor;

  // 3D scenes only.
  bool three_d = false;
  std::optional<Clip> clip;
  double spacing = 0;
  vtkNew<vtkTextActor> caption;  // 3D: which way the camera looks; 2D: the slip surfaces' legend
  vtkNew<vtkPolyData> behind;                           // --clip: the material behind the cut layer
  std::vector<vtkSmartPointer<vtkActor>> behind_actors;  // one per field

  Impl(int w, int h) : context(w, h) {}

  // The colour bar of `f` at the bottom centre, hidden until render() shows it.
  void add_bar(const FieldStyle& f, vtkLookupTable* lut, int w, int h) {
    // The bar with its labels below it; its title is a text actor above it (the scalar bar's
    // own title collides with the labels at fixed font sizes).
    auto bar = vtkSmartPointer<vtkScalarBarActor>::New();
    bar->SetLookupTable(lut);
    bar->SetOrientationToHorizontal();
    bar->SetNumberOfLabels(6);
    bar->SetMaximumNumberOfColors(256);
    bar->SetLabelFormat(label_format(f).c_str());
    bar->SetTextPositionToPrecedeScalarBar();
    bar->UnconstrainedFontSizeOn();
    bar->SetBarRatio(0.45);
    bar->DrawTickLabelsOn();
    bar->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    bar->GetPositionCoordinate()->SetValue(0.25, 0.01);
    bar->SetWidth(0.5);
    bar->SetHeight(0.10);
    style_text(bar->GetLabelTextProperty(), 0.024 * h);
    bar->GetLabelTextProperty()->SetFontFamilyToArial();  // the bar ignores font files; digits only
    annotation->AddViewProp(bar);
    auto bar_title = vtkSmartPointer<vtkTextActor>::New();
    bar_title->SetInput(f.bar_title.c_str());
    style_text(bar_title->GetTextProperty(), 0.028 * h);
    bar_title->GetTextProperty()->SetJustificationToCentered();
    bar_title->GetTextProperty()->SetVerticalJustificationToBottom();
    bar_title->SetPosition(w / 2.0, 0.115 * h);
    annotation->AddViewProp(bar_title);
    bar_titles.push_back(bar_title);
    bars.push_back(bar);
  }

  void add_title(int h) {
    style_text(title->GetTextProperty(), 0.036 * h);
    title->GetTextProperty()->SetVerticalJustificationToTop();
    title->SetPosition(side_margin * h, h - 0.025 * h);
    annotation->AddViewProp(title);
  }

  void set_up_grab() {
    grab->SetInput(window);
    grab->SetInputBufferTypeToRGB();
    grab->ReadFrontBufferOff();
    grab->ShouldRerenderOff();  // render() renders once, then reads
  }

  // An actor drawing `data` coloured by field `f` with splats of `radius` and `shader` (or the
  // mapper's default splat when null).
  vtkSmartPointer<vtkActor> field_actor(vtkPolyData* data, const FieldStyle& f, vtkLookupTable* lut,
                                        double radius, const char* shader) {
    auto mapper = disc_mapper(data, radius);
    if (shader) mapper->SetSplatShaderCode(shader);  // none: the mapper's own flat disc (2D)
    mapper->SetLookupTable(lut);
    mapper->SetScalarModeToUsePointFieldData();
    mapper->SelectColorArray(f.array.c_str());
    mapper->SetScalarRange(f.min, f.max);
    mapper->UseLookupTableScalarRangeOn();
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    flat_colours(actor);
    renderer->AddActor(actor);
    return actor;
  }
};

Scene::Scene(const View2D& view, double disc_radius, const std::vector<FieldStyle>& fields)
    : impl_(std::make_unique<Impl>(view.width, view.height)), view_(view) {
  Impl& s = *impl_;
  const int w = view.width, h = view.height;
  disc_radius = std::max(disc_radius, 0.75 * view.world_per_pixel);  // never sub-pixel

  adopt_current_context(*s.window, w, h);  // a window on the context made above
  s.window->AddRenderer(s.renderer);
  s.renderer->SetBackground(background_rgb[0], background_rgb[1], background_rgb[2]);

  // Boundary discs in grey, a little behind the material.
  s.boundary_actor->SetMapper(disc_mapper(s.boundary, disc_radius));
  s.boundary_actor->GetMapper()->ScalarVisibilityOff();
  s.boundary_actor->GetProperty()->SetColor(boundary_rgb[0], boundary_rgb[1], boundary_rgb[2]);
  s.boundary_actor->SetPosition(0, 0, -0.5 * disc_radius);
  flat_colours(s.boundary_actor);
  s.renderer->AddActor(s.boundary_actor);

  // One material actor and one colour bar per field, sharing the material data; render()
  // shows the pair asked for.
  for (const FieldStyle& f : fields) {
    auto lut = make_lookup_table(f.map, f.min, f.max, f.log);
    s.field_actors.push_back(s.field_actor(s.material, f, lut, disc_radius, nullptr));

    s.add_bar(f, lut, w, h);
  }

  s.add_title(h);

  // The slip surfaces' polylines in front of the material, coloured by their kind (set_slip).
  vtkNew<vtkPolyDataMapper> slip_mapper;
  slip_mapper->SetInputData(s.slip);
  slip_mapper->SetScalarModeToUseCellData();
  slip_mapper->SetColorModeToDirectScalars();
  s.slip_actor->SetMapper(slip_mapper);
  s.slip_actor->GetProperty()->SetLineWidth(static_cast<float>(std::max(2.0, h / 240.0)));
  s.slip_actor->SetPosition(0, 0, 0.5 * disc_radius);
  flat_colours(s.slip_actor);
  s.renderer->AddActor(s.slip_actor);
  // Their legend: a second, smaller line under the title (as the 3D views' caption), empty
  // until set_slip_legend().
  style_text(s.caption->GetTextProperty(), 0.022 * h);
  s.caption->GetTextProperty()->SetVerticalJustificationToTop();
  s.caption->SetPosition(side_margin * h, h - 0.068 * h);
  s.annotation->AddViewProp(s.caption);

  // The fixed 2D camera (parallel projection, looking down -z).
  vtkCamera* cam = s.renderer->GetActiveCamera();
  cam->ParallelProjectionOn();
  const double dist = 1000 * view.world_per_pixel * std::max(w, h);
  cam->SetFocalPoint(view.centre_x, view.centre_y, 0);
  cam->SetPosition(view.centre_x, view.centre_y, dist);
  cam->SetViewUp(0, 1, 0);
  cam->SetParallelScale(view.world_per_pixel * h / 2);
  cam->SetClippingRange(dist - 10 * disc_radius, dist + 10 * disc_radius);

  s.set_up_grab();
}

Scene::Scene(const View3D& view, double spacing, const std::vector<FieldStyle>& fields,
             std::optional<Clip> clip)
    : impl_(std::make_unique<Impl>(view.width, view.height)) {
  Impl& s = *impl_;
  const int w = view.width, h = view.height;
  s.three_d = true;
  s.clip = clip;
  s.spacing = spacing;

  adopt_current_context(*s.window, w, h);
  s.window->SetNumberOfLayers(2);
  s.window->AddRenderer(s.renderer);
  s.renderer->SetBackground(background_rgb[0], background_rgb[1], background_rgb[2]);
  s.renderer->SetLayer(0);
  s.overlay->SetLayer(1);
  s.overlay->InteractiveOff();
  s.window->AddRenderer(s.overlay);
  s.annotation = s.overlay;

  const double min_radius = 0.75 * view.world_per_pixel;  // never sub-pixel
  const double radius =
      std::max((clip ? disc_radius_spacings : sphere_radius_spacings) * spacing, min_radius);

  if (clip) {
    // The boundary of the cut layer in grey, as in 2D.
    s.boundary_actor->SetMapper(disc_mapper(s.boundary, radius));
    s.boundary_actor->GetMapper()->ScalarVisibilityOff();
    s.boundary_actor->GetProperty()->SetColor(boundary_rgb[0], boundary_rgb[1], boundary_rgb[2]);
    flat_colours(s.boundary_actor);
  } else {
    // The boundary faint: translucent light grey, drawn after the material and writing no
    // depth, so walls in front of the material veil it only lightly.
    s.boundary_actor->SetMapper(disc_mapper(s.boundary, radius));
    s.boundary_actor->GetMapper()->ScalarVisibilityOff();
    s.boundary_actor->GetProperty()->SetColor(faint_boundary_rgb[0], faint_boundary_rgb[1],
                                              faint_boundary_rgb[2]);
    s.boundary_actor->GetProperty()->SetOpacity(faint_boundary_opacity);
    flat_colours(s.boundary_actor);
  }
  s.renderer->AddActor(s.boundary_actor);

  for (const FieldStyle& f : fields) {
    auto lut = make_lookup_table(f.map, f.min, f.max, f.log);
    s.field_actors.push_back(s.field_actor(s.material, f, lut, radius, clip ? disc_shader : sphere_shader));
    if (clip) s.behind_actors.push_back(s.field_actor(s.behind, f, lut, radius, faded_disc_shader));
    s.add_bar(f, lut, w, h);
  }
  s.add_title(h);
  s.caption->SetInput(view_caption(clip).c_str());
  // A second, smaller line under the title.
  style_text(s.caption->GetTextProperty(), 0.022 * h);
  s.caption->GetTextProperty()->SetVerticalJustificationToTop();
  s.caption->SetPosition(side_margin * h, h - 0.068 * h);
  s.annotation->AddViewProp(s.caption);

  // The fixed camera: parallel projection along -towards, framing view's box.
  vtkCamera* cam = s.renderer->GetActiveCamera();
  cam->ParallelProjectionOn();
  const double reach = view.depth_half + 10 * radius;
  const double dist = 2 * reach;
  const Vec3& c = view.centre;
  const Vec3& t = view.axes.towards;
  cam->SetFocalPoint(c[0], c[1], c[2]);
  cam->SetPosition(c[0] + dist * t[0], c[1] + dist * t[1], c[2] + dist * t[2]);
  cam->SetViewUp(view.axes.up[0], view.axes.up[1], view.axes.up[2]);
  cam->SetParallelScale(view.world_per_pixel * h / 2);
  cam->SetClippingRange(dist - reach, dist + reach);

  s.set_up_grab();
}

Scene::~Scene() = default;

namespace {

// The points of `points` with pick(i), and the same subset of each of `fields` (may be null).
void copy_subset(vtkPoints* points, const std::map<std::string, vtkSmartPointer<vtkFloatArray>>* fields,
                 const std::vector<char>& pick, vtkPolyData* out) {
  vtkIdType n = 0;
  for (char p : pick) n += p;
  auto sub = vtkSmartPointer<vtkPoints>::New();
  sub->SetDataTypeToFloat();
  sub->SetNumberOfPoints(n);
  vtkPointData* pd = out->GetPointData();
  pd->Initialize();
  std::vector<std::pair<vtkFloatArray*, vtkFloatArray*>> copies;
  if (fields)
    for (const auto& [name, array] : *fields) {
      auto a = vtkSmartPointer<vtkFloatArray>::New();
      a->SetName(name.c_str());
      a->SetNumberOfTuples(n);
      pd->AddArray(a);
      copies.emplace_back(array.Get(), a.Get());
    }
  vtkIdType k = 0;
  for (vtkIdType i = 0; i < static_cast<vtkIdType>(pick.size()); ++i) {
    if (!pick[i]) continue;
    double x[3];
    points->GetPoint(i, x);
    sub->SetPoint(k, x);
    for (auto& [from, to] : copies) to->SetValue(k, from->GetValue(i));
    ++k;
  }
  out->SetPoints(sub);
}

}  // namespace

void Scene::set_frame(const FrameData& frame) {
  Impl& s = *impl_;
  if (!s.clip) {
    s.material->SetPoints(frame.material);
    vtkPointData* pd = s.material->GetPointData();
    pd->Initialize();
    for (const auto& [name, array] : frame.fields) pd->AddArray(array);
    s.boundary->SetPoints(frame.boundary);
    return;
  }
  // --clip: the cut layer (AXIS in [VALUE - layer, VALUE]), the material behind it, the
  // boundary of the layer.
  const int a = axis_index(s.clip->axis);
  const double top = s.clip->value, layer_bottom = top - cut_layer_spacings * s.spacing;
  auto side = [&](vtkPoints* p, bool in_layer) {
    std::vector<char> pick(static_cast<size_t>(p->GetNumberOfPoints()));
    for (vtkIdType i = 0; i < p->GetNumberOfPoints(); ++i) {
      const double c = p->GetPoint(i)[a];
      pick[i] = c <= top && (in_layer ? c >= layer_bottom : c < layer_bottom);
    }
    return pick;
  };
  copy_subset(frame.material, &frame.fields, side(frame.material, true), s.material);
  copy_subset(frame.material, &frame.fields, side(frame.material, false), s.behind);
  copy_subset(frame.boundary, nullptr, side(frame.boundary, true), s.boundary);
}

void Scene::set_slip(vtkPolyData* lines) {
  Impl& s = *impl_;
  s.slip->Initialize();
  if (!lines || s.three_d) return;
  s.slip->SetPoints(lines->GetPoints());
  s.slip->SetLines(lines->GetLines());
  vtkDataArray* kind = lines->GetCellData()->GetArray("kind");
  vtkNew<vtkUnsignedCharArray> rgb;
  rgb->SetNumberOfComponents(3);
  rgb->SetNumberOfTuples(lines->GetNumberOfCells());
  for (vtkIdType c = 0; c < lines->GetNumberOfCells(); ++c) {
    const bool dead = kind && kind->GetComponent(c, 0) == 1;
    const std::array<double, 3>& colour = dead ? slip_dead_zone_rgb : slip_plastic_rgb;
    rgb->SetTuple3(c, 255 * colour[0], 255 * colour[1], 255 * colour[2]);
  }
  s.slip->GetCellData()->SetScalars(rgb);
}

void Scene::set_slip_legend(const std::string& legend) {
  if (!impl_->three_d) impl_->caption->SetInput(legend.c_str());
}

vtkImageData* Scene::render(size_t field, const std::string& title) {
  Impl& s = *impl_;
  for (size_t i = 0; i < s.field_actors.size(); ++i) {
    s.field_actors[i]->SetVisibility(i == field);
    if (i < s.behind_actors.size()) s.behind_actors[i]->SetVisibility(i == field);
    s.bars[i]->SetVisibility(i == field);
    s.bar_titles[i]->SetVisibility(i == field);
  }
  s.title->SetInput(title.c_str());
  s.window->Render();
  s.grab->Modified();
  s.grab->Update();
  return s.grab->GetOutput();
}

std::string Scene::gl_version() const { return impl_->context.gl_version(); }

}  // namespace gransph::render
