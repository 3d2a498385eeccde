#include "scene.hpp"

#include "osmesa_context.hpp"

#include <vtkActor.h>
#include <vtkActor2D.h>
#include <vtkCellArray.h>
#include <vtkIdList.h>
#include <vtkPoints.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkProperty2D.h>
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

#include <fmt/format.h>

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

// What one view draws: the particles, the lines over them, and (side by side) its label.
struct Panel {
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkPolyData> material, boundary;
  vtkNew<vtkActor> boundary_actor;
  std::vector<vtkSmartPointer<vtkActor>> field_actors;
  vtkNew<vtkPolyData> slip;  // 2D: the slip surfaces' polylines, over the material
  vtkNew<vtkActor> slip_actor;
  vtkNew<vtkPolyData> outline;  // 2D: the initial column's outline, dashed
  vtkNew<vtkActor> outline_actor;
  vtkNew<vtkPolyData> bed_frame;  // 2D: the bed frame's arrows, in pixels
  vtkNew<vtkActor2D> bed_frame_actor;
  std::array<vtkNew<vtkTextActor>, 3> bed_frame_text;  // "s", "n", "bed 20°"
  vtkNew<vtkTextActor> label;  // side by side: the run's name
  vtkNew<vtkPolyData> behind;                           // 3D --clip: the material behind the cut layer
  std::vector<vtkSmartPointer<vtkActor>> behind_actors;  // one per field
};

struct Scene::Impl {
  OSMesaContext context;
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  std::vector<std::unique_ptr<Panel>> panels;
  // Where the colour bars and the title go: the scene's renderer (2D, one panel), or a layer of
  // their own above it (3D: VTK's translucent pass, used for the faint boundary, misplaces the
  // bar's labels onto the bar when they share its renderer; side by side: over every panel).
  vtkRenderer* annotation = nullptr;
  vtkNew<vtkRenderer> overlay;
  std::vector<vtkSmartPointer<vtkScalarBarActor>> bars;
  std::vector<vtkSmartPointer<vtkTextActor>> bar_titles;
  vtkNew<vtkTextActor> title;
  vtkNew<vtkWindowToImageFilter> grab;
  vtkNew<vtkPolyData> scale_bar;  // 2D and --clip: a bar of a round length in metres, in pixels
  vtkNew<vtkActor2D> scale_bar_actor;
  vtkNew<vtkTextActor> scale_bar_text;

  // 3D scenes only.
  bool three_d = false;
  std::optional<Clip> clip;
  double spacing = 0;
  vtkNew<vtkTextActor> caption;  // 3D: which way the camera looks; 2D: the slip surfaces' legend
  int width = 0, height = 0;     // the whole picture [px]

  Impl(int w, int h, int n_panels) : context(w, h), width(w), height(h) {
    for (int k = 0; k < n_panels; ++k) panels.push_back(std::make_unique<Panel>());
  }
  Panel& main() { return *panels.front(); }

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

  // A scale bar `pixels` long for `metres`, in the colour-bar band's left part.
  void add_scale_bar(double metres, double pixels) {
    const double h = height, x0 = side_margin * h + 0.01 * h, y = 0.045 * h, tick = 0.012 * h;
    vtkNew<vtkPoints> pts;
    vtkNew<vtkCellArray> lines;
    auto segment = [&](double ax, double ay, double bx, double by) {
      const vtkIdType a = pts->InsertNextPoint(ax, ay, 0), b = pts->InsertNextPoint(bx, by, 0);
      const vtkIdType ids[2] = {a, b};
      lines->InsertNextCell(2, ids);
    };
    segment(x0, y, x0 + pixels, y);
    segment(x0, y - tick, x0, y + tick);
    segment(x0 + pixels, y - tick, x0 + pixels, y + tick);
    scale_bar->SetPoints(pts);
    scale_bar->SetLines(lines);
    pixel_lines(scale_bar, scale_bar_actor, std::max(2.0, h / 360.0));
    scale_bar_text->SetInput(scale_bar_label(metres).c_str());
    style_text(scale_bar_text->GetTextProperty(), 0.024 * h);
    scale_bar_text->GetTextProperty()->SetJustificationToCentered();
    scale_bar_text->GetTextProperty()->SetVerticalJustificationToBottom();
    scale_bar_text->SetPosition(x0 + pixels / 2, y + 1.6 * tick);
    annotation->AddViewProp(scale_bar_text);
  }

  // Lines in pixel coordinates, in the annotation layer, in the text colour.
  void pixel_lines(vtkPolyData* data, vtkActor2D* actor, double width_px) {
    vtkNew<vtkPolyDataMapper2D> mapper;
    mapper->SetInputData(data);
    actor->SetMapper(mapper);
    actor->GetProperty()->SetColor(text_rgb[0], text_rgb[1], text_rgb[2]);
    actor->GetProperty()->SetLineWidth(static_cast<float>(width_px));
    annotation->AddViewProp(actor);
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
  vtkSmartPointer<vtkActor> field_actor(vtkRenderer* renderer, vtkPolyData* data, const FieldStyle& f,
                                        vtkLookupTable* lut, double radius, const char* shader) {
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

Scene::Scene(const View2D& view, double disc_radius, const std::vector<FieldStyle>& fields, int panels)
    : impl_(std::make_unique<Impl>(panels * view.width, view.height, std::max(panels, 1))), view_(view) {
  Impl& s = *impl_;
  const int w = s.width, h = view.height;
  const int n_panels = static_cast<int>(s.panels.size());
  disc_radius = std::max(disc_radius, 0.75 * view.world_per_pixel);  // never sub-pixel

  adopt_current_context(*s.window, w, h);  // a window on the context made above
  if (n_panels > 1) {
    s.window->SetNumberOfLayers(2);
    s.overlay->SetLayer(1);
    s.overlay->InteractiveOff();
    s.annotation = s.overlay;
  } else {
    s.annotation = s.main().renderer;
  }

  std::vector<vtkSmartPointer<vtkLookupTable>> luts;
  for (const FieldStyle& f : fields) luts.push_back(make_lookup_table(f.map, f.min, f.max, f.log));
  const float line_px = static_cast<float>(std::max(2.0, h / 240.0));
  for (int k = 0; k < n_panels; ++k) {
    Panel& p = *s.panels[static_cast<size_t>(k)];
    s.window->AddRenderer(p.renderer);
    p.renderer->SetBackground(background_rgb[0], background_rgb[1], background_rgb[2]);
    p.renderer->SetViewport(static_cast<double>(k) / n_panels, 0, static_cast<double>(k + 1) / n_panels, 1);
    p.renderer->SetLayer(0);

    // Boundary discs in grey, a little behind the material.
    p.boundary_actor->SetMapper(disc_mapper(p.boundary, disc_radius));
    p.boundary_actor->GetMapper()->ScalarVisibilityOff();
    p.boundary_actor->GetProperty()->SetColor(boundary_rgb[0], boundary_rgb[1], boundary_rgb[2]);
    p.boundary_actor->SetPosition(0, 0, -0.5 * disc_radius);
    flat_colours(p.boundary_actor);
    p.renderer->AddActor(p.boundary_actor);

    // One material actor per field, sharing the material data; render() shows the one asked for.
    for (size_t f = 0; f < fields.size(); ++f)
      p.field_actors.push_back(s.field_actor(p.renderer, p.material, fields[f], luts[f], disc_radius, nullptr));

    // The slip surfaces' polylines in front of the material, coloured by their kind (set_slip).
    vtkNew<vtkPolyDataMapper> slip_mapper;
    slip_mapper->SetInputData(p.slip);
    slip_mapper->SetScalarModeToUseCellData();
    slip_mapper->SetColorModeToDirectScalars();
    p.slip_actor->SetMapper(slip_mapper);
    p.slip_actor->GetProperty()->SetLineWidth(line_px);
    p.slip_actor->SetPosition(0, 0, 0.5 * disc_radius);
    flat_colours(p.slip_actor);
    p.renderer->AddActor(p.slip_actor);

    // The initial column's outline (set_outline), in front of the material too.
    vtkNew<vtkPolyDataMapper> outline_mapper;
    outline_mapper->SetInputData(p.outline);
    outline_mapper->ScalarVisibilityOff();
    p.outline_actor->SetMapper(outline_mapper);
    p.outline_actor->GetProperty()->SetColor(outline_rgb[0], outline_rgb[1], outline_rgb[2]);
    p.outline_actor->GetProperty()->SetLineWidth(std::max(1.5f, line_px * 0.75f));
    p.outline_actor->SetPosition(0, 0, 0.4 * disc_radius);
    flat_colours(p.outline_actor);
    p.renderer->AddActor(p.outline_actor);

    // The fixed 2D camera (parallel projection, looking down -z); every panel the same scale.
    vtkCamera* cam = p.renderer->GetActiveCamera();
    cam->ParallelProjectionOn();
    const double dist = 1000 * view.world_per_pixel * std::max(view.width, h);
    cam->SetFocalPoint(view.centre_x, view.centre_y, 0);
    cam->SetPosition(view.centre_x, view.centre_y, dist);
    cam->SetViewUp(0, 1, 0);
    cam->SetParallelScale(view.world_per_pixel * h / 2);
    cam->SetClippingRange(dist - 10 * disc_radius, dist + 10 * disc_radius);

    if (n_panels > 1) {  // the run's name over its panel
      style_text(p.label->GetTextProperty(), 0.028 * h);
      p.label->GetTextProperty()->SetJustificationToCentered();
      p.label->GetTextProperty()->SetVerticalJustificationToTop();
      p.label->SetPosition((k + 0.5) * view.width, h - 0.068 * h);
      s.annotation->AddViewProp(p.label);
    }
  }
  if (n_panels > 1) s.window->AddRenderer(s.overlay);

  for (size_t f = 0; f < fields.size(); ++f) s.add_bar(fields[f], luts[f], w, h);
  s.add_title(h);

  // A scale bar of a round length, at most about a sixth of a panel's width.
  const double bar_m = scale_bar_length(0.16 * std::max(view.width, h) * view.world_per_pixel);
  s.add_scale_bar(bar_m, bar_m / view.world_per_pixel);

  // The slip surfaces' legend: a second, smaller line under the title (as the 3D views'
  // caption), empty until set_slip_legend().
  style_text(s.caption->GetTextProperty(), 0.022 * h);
  s.caption->GetTextProperty()->SetVerticalJustificationToTop();
  s.caption->SetPosition(side_margin * h, h - 0.068 * h);
  s.annotation->AddViewProp(s.caption);

  s.set_up_grab();
}

Scene::Scene(const View3D& view, double spacing, const std::vector<FieldStyle>& fields,
             std::optional<Clip> clip)
    : impl_(std::make_unique<Impl>(view.width, view.height, 1)) {
  Impl& s = *impl_;
  Panel& p = s.main();
  const int w = view.width, h = view.height;
  s.three_d = true;
  s.clip = clip;
  s.spacing = spacing;

  adopt_current_context(*s.window, w, h);
  s.window->SetNumberOfLayers(2);
  s.window->AddRenderer(p.renderer);
  p.renderer->SetBackground(background_rgb[0], background_rgb[1], background_rgb[2]);
  p.renderer->SetLayer(0);
  s.overlay->SetLayer(1);
  s.overlay->InteractiveOff();
  s.window->AddRenderer(s.overlay);
  s.annotation = s.overlay;

  const double min_radius = 0.75 * view.world_per_pixel;  // never sub-pixel
  const double radius =
      std::max((clip ? disc_radius_spacings : sphere_radius_spacings) * spacing, min_radius);

  if (clip) {
    // The boundary of the cut layer in grey, as in 2D.
    p.boundary_actor->SetMapper(disc_mapper(p.boundary, radius));
    p.boundary_actor->GetMapper()->ScalarVisibilityOff();
    p.boundary_actor->GetProperty()->SetColor(boundary_rgb[0], boundary_rgb[1], boundary_rgb[2]);
    flat_colours(p.boundary_actor);
  } else {
    // The boundary faint: translucent light grey, drawn after the material and writing no
    // depth, so walls in front of the material veil it only lightly.
    p.boundary_actor->SetMapper(disc_mapper(p.boundary, radius));
    p.boundary_actor->GetMapper()->ScalarVisibilityOff();
    p.boundary_actor->GetProperty()->SetColor(faint_boundary_rgb[0], faint_boundary_rgb[1],
                                              faint_boundary_rgb[2]);
    p.boundary_actor->GetProperty()->SetOpacity(faint_boundary_opacity);
    flat_colours(p.boundary_actor);
  }
  p.renderer->AddActor(p.boundary_actor);

  for (const FieldStyle& f : fields) {
    auto lut = make_lookup_table(f.map, f.min, f.max, f.log);
    p.field_actors.push_back(s.field_actor(p.renderer, p.material, f, lut, radius, clip ? disc_shader : sphere_shader));
    if (clip) p.behind_actors.push_back(s.field_actor(p.renderer, p.behind, f, lut, radius, faded_disc_shader));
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
  vtkCamera* cam = p.renderer->GetActiveCamera();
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

  // The cut's face is square-on: a scale bar reads true there.
  if (clip) {
    const double bar_m = scale_bar_length(0.16 * w * view.world_per_pixel);
    s.add_scale_bar(bar_m, bar_m / view.world_per_pixel);
  }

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

void Scene::set_frame(const FrameData& frame, int panel) {
  Impl& s = *impl_;
  Panel& p = *s.panels.at(static_cast<size_t>(panel));
  if (!s.clip) {
    p.material->SetPoints(frame.material);
    vtkPointData* pd = p.material->GetPointData();
    pd->Initialize();
    for (const auto& [name, array] : frame.fields) pd->AddArray(array);
    p.boundary->SetPoints(frame.boundary);
    return;
  }
  // --clip: the cut layer (AXIS in [VALUE - layer, VALUE]), the material behind it, the
  // boundary of the layer.
  const int a = axis_index(s.clip->axis);
  const double top = s.clip->value, layer_bottom = top - cut_layer_spacings * s.spacing;
  auto side = [&](vtkPoints* pts, bool in_layer) {
    std::vector<char> pick(static_cast<size_t>(pts->GetNumberOfPoints()));
    for (vtkIdType i = 0; i < pts->GetNumberOfPoints(); ++i) {
      const double c = pts->GetPoint(i)[a];
      pick[i] = c <= top && (in_layer ? c >= layer_bottom : c < layer_bottom);
    }
    return pick;
  };
  copy_subset(frame.material, &frame.fields, side(frame.material, true), p.material);
  copy_subset(frame.material, &frame.fields, side(frame.material, false), p.behind);
  copy_subset(frame.boundary, nullptr, side(frame.boundary, true), p.boundary);
}

void Scene::set_slip(vtkPolyData* lines, int panel) {
  Impl& s = *impl_;
  Panel& p = *s.panels.at(static_cast<size_t>(panel));
  p.slip->Initialize();
  if (!lines || s.three_d) return;
  p.slip->SetPoints(lines->GetPoints());
  p.slip->SetLines(lines->GetLines());
  vtkDataArray* kind = lines->GetCellData()->GetArray("kind");
  vtkNew<vtkUnsignedCharArray> rgb;
  rgb->SetNumberOfComponents(3);
  rgb->SetNumberOfTuples(lines->GetNumberOfCells());
  for (vtkIdType c = 0; c < lines->GetNumberOfCells(); ++c) {
    const bool dead = kind && kind->GetComponent(c, 0) == 1;
    const std::array<double, 3>& colour = dead ? slip_dead_zone_rgb : slip_plastic_rgb;
    rgb->SetTuple3(c, 255 * colour[0], 255 * colour[1], 255 * colour[2]);
  }
  p.slip->GetCellData()->SetScalars(rgb);
}

void Scene::set_slip_legend(const std::string& legend) {
  if (!impl_->three_d && impl_->panels.size() == 1) impl_->caption->SetInput(legend.c_str());
}

void Scene::set_outline(vtkPolyData* lines, int panel) {
  Impl& s = *impl_;
  Panel& p = *s.panels.at(static_cast<size_t>(panel));
  p.outline->Initialize();
  if (!lines || s.three_d) return;
  // Dashes of about 9 px with gaps of 6 px along each polyline, so that the outline reads as a
  // guide and not as the slip surfaces' solid lines.
  const double dash = 9 * view_.world_per_pixel, gap = 6 * view_.world_per_pixel;
  vtkNew<vtkPoints> pts;
  vtkNew<vtkCellArray> cells;
  vtkCellArray* in = lines->GetLines();
  in->InitTraversal();
  vtkNew<vtkIdList> ids;
  while (in->GetNextCell(ids)) {
    double along = 0;  // position in the dash-gap period
    for (vtkIdType k = 0; k + 1 < ids->GetNumberOfIds(); ++k) {
      double a[3], b[3];
      lines->GetPoint(ids->GetId(k), a);
      lines->GetPoint(ids->GetId(k + 1), b);
      const double len = std::hypot(b[0] - a[0], b[1] - a[1]);
      for (double t = 0; t < len;) {
        const bool on = along < dash;
        const double step = std::min(len - t, (on ? dash : dash + gap) - along);
        if (on) {
          const double u0 = t / len, u1 = (t + step) / len;
          const vtkIdType i0 = pts->InsertNextPoint(a[0] + u0 * (b[0] - a[0]), a[1] + u0 * (b[1] - a[1]), 0);
          const vtkIdType i1 = pts->InsertNextPoint(a[0] + u1 * (b[0] - a[0]), a[1] + u1 * (b[1] - a[1]), 0);
          const vtkIdType seg[2] = {i0, i1};
          cells->InsertNextCell(2, seg);
        }
        t += step, along += step;
        if (along >= dash + gap - 1e-12 * dash) along = 0;
      }
    }
  }
  p.outline->SetPoints(pts);
  p.outline->SetLines(cells);
}

void Scene::set_bed_frame(double degrees, const std::string& caption, int panel) {
  Impl& s = *impl_;
  if (s.three_d) return;
  Panel& p = *s.panels.at(static_cast<size_t>(panel));
  const double h = s.height, arm = 0.075 * h, th = degrees * M_PI / 180;
  // Bottom right of the colour-bar band, right of the colour bar (0.25 .. 0.75 of the width);
  // side by side, the left panels' frames left of the bar, right of the scale bar.
  const bool last = panel + 1 == static_cast<int>(s.panels.size());
  const double right_end = last ? s.width : 0.25 * s.width;
  // Raised on steep beds, so that the label at the tip of s stays in the picture.
  const double ox = right_end - side_margin * h - 1.3 * arm,
               oy = 0.06 * h + std::max(0.0, 1.22 * arm * std::sin(th) - 0.045 * h);
  const std::array<double, 2> along{std::cos(th), -std::sin(th)}, normal{std::sin(th), std::cos(th)};
  vtkNew<vtkPoints> pts;
  vtkNew<vtkCellArray> cells;
  auto segment = [&](double ax, double ay, double bx, double by) {
    const vtkIdType ids[2] = {pts->InsertNextPoint(ax, ay, 0), pts->InsertNextPoint(bx, by, 0)};
    cells->InsertNextCell(2, ids);
  };
  auto arrow = [&](const std::array<double, 2>& d) {
    const double tx = ox + arm * d[0], ty = oy + arm * d[1], head = 0.25 * arm, c = std::cos(0.45), sn = std::sin(0.45);
    segment(ox, oy, tx, ty);
    // The head: the shaft turned back by ±26°.
    segment(tx, ty, tx - head * (c * d[0] - sn * d[1]), ty - head * (sn * d[0] + c * d[1]));
    segment(tx, ty, tx - head * (c * d[0] + sn * d[1]), ty - head * (-sn * d[0] + c * d[1]));
  };
  arrow(along);
  arrow(normal);
  segment(ox - 0.3 * arm, oy, ox + 1.1 * arm, oy);  // the horizontal the inclination is measured from
  p.bed_frame->SetPoints(pts);
  p.bed_frame->SetLines(cells);
  if (!p.bed_frame_actor->GetMapper()) s.pixel_lines(p.bed_frame, p.bed_frame_actor, std::max(1.5, h / 480.0));

  const std::array<std::string, 3> text{"s", "n", caption};
  const std::array<std::array<double, 2>, 3> at{
      std::array<double, 2>{ox + 1.22 * arm * along[0], oy + 1.22 * arm * along[1]},
      std::array<double, 2>{ox + 1.22 * arm * normal[0], oy + 1.22 * arm * normal[1]},
      std::array<double, 2>{ox - 0.5 * arm, oy + 0.5 * arm}};
  for (size_t k = 0; k < 3; ++k) {
    vtkTextActor* t = p.bed_frame_text[k];
    t->SetInput(text[k].c_str());
    style_text(t->GetTextProperty(), (k < 2 ? 0.024 : 0.020) * h);
    t->GetTextProperty()->SetJustification(k < 2 ? VTK_TEXT_CENTERED : VTK_TEXT_RIGHT);
    t->GetTextProperty()->SetVerticalJustificationToCentered();
    t->SetPosition(at[k][0], at[k][1]);
    if (!s.annotation->HasViewProp(t)) s.annotation->AddViewProp(t);
  }
}

void Scene::set_panel_label(const std::string& label, int panel) {
  impl_->panels.at(static_cast<size_t>(panel))->label->SetInput(label.c_str());
}

vtkImageData* Scene::render(size_t field, const std::string& title) {
  Impl& s = *impl_;
  for (auto& p : s.panels)
    for (size_t i = 0; i < p->field_actors.size(); ++i) {
      p->field_actors[i]->SetVisibility(i == field);
      if (i < p->behind_actors.size()) p->behind_actors[i]->SetVisibility(i == field);
    }
  for (size_t i = 0; i < s.bars.size(); ++i) {
    s.bars[i]->SetVisibility(i == field);
    s.bar_titles[i]->SetVisibility(i == field);
  }
  s.title->SetInput(title.c_str());
  s.window->Render();
  s.grab->Modified();
  s.grab->Update();
  return s.grab->GetOutput();
}

double scale_bar_length(double at_most) {
  if (!(at_most > 0) || !std::isfinite(at_most)) return 0;
  const double decade = std::pow(10.0, std::floor(std::log10(at_most)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * decade <= at_most * (1 + 1e-12)) return m * decade;
  return decade;
}

std::string scale_bar_label(double metres) {
  if (metres < 0.01) return fmt::format("{:g} mm", std::round(metres * 1e6) / 1e3);
  if (metres < 1) return fmt::format("{:g} m", std::round(metres * 1e4) / 1e4);
  return fmt::format("{:g} m", metres);
}

std::string Scene::gl_version() const { return impl_->context.gl_version(); }

}  // namespace gransph::render
