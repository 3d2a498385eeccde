#include "scene.hpp"

#include "osmesa_context.hpp"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPointGaussianMapper.h>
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

View2D fit_view(const std::array<double, 4>& bounds, double disc_radius, int width, int height) {
  double x0 = bounds[0], x1 = bounds[1], y0 = bounds[2], y1 = bounds[3];
  if (!(x0 <= x1 && y0 <= y1)) x0 = y0 = 0, x1 = y1 = 1;  // nothing to frame
  // Margin: the discs' reach plus 4% of the larger extent (never zero).
  const double extent = std::max({x1 - x0, y1 - y0, 4 * disc_radius, 1e-9});
  const double margin = disc_radius + 0.04 * extent;
  x0 -= margin, x1 += margin, y0 -= margin, y1 += margin;

  const double h = height;
  const std::array<double, 4> area{side_margin * h, width - side_margin * h, bar_band * h,
                                   h - title_band * h};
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
  vtkNew<vtkPolyData> material, boundary;
  vtkNew<vtkActor> boundary_actor;
  std::vector<vtkSmartPointer<vtkActor>> field_actors;
  std::vector<vtkSmartPointer<vtkScalarBarActor>> bars;
  std::vector<vtkSmartPointer<vtkTextActor>> bar_titles;
  vtkNew<vtkTextActor> title;
  vtkNew<vtkWindowToImageFilter> grab;

  Impl(int w, int h) : context(w, h) {}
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
    auto mapper = disc_mapper(s.material, disc_radius);
    mapper->SetLookupTable(lut);
    mapper->SetScalarModeToUsePointFieldData();
    mapper->SelectColorArray(f.array.c_str());
    mapper->SetScalarRange(f.min, f.max);
    mapper->UseLookupTableScalarRangeOn();
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    flat_colours(actor);
    s.renderer->AddActor(actor);
    s.field_actors.push_back(actor);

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
    s.renderer->AddViewProp(bar);
    auto bar_title = vtkSmartPointer<vtkTextActor>::New();
    bar_title->SetInput(f.bar_title.c_str());
    style_text(bar_title->GetTextProperty(), 0.028 * h);
    bar_title->GetTextProperty()->SetJustificationToCentered();
    bar_title->GetTextProperty()->SetVerticalJustificationToBottom();
    bar_title->SetPosition(w / 2.0, 0.115 * h);
    s.renderer->AddViewProp(bar_title);
    s.bar_titles.push_back(bar_title);
    s.bars.push_back(bar);
  }

  style_text(s.title->GetTextProperty(), 0.036 * h);
  s.title->GetTextProperty()->SetVerticalJustificationToTop();
  s.title->SetPosition(side_margin * h, h - 0.025 * h);
  s.renderer->AddViewProp(s.title);

  // The fixed 2D camera (parallel projection, looking down -z).
  vtkCamera* cam = s.renderer->GetActiveCamera();
  cam->ParallelProjectionOn();
  const double dist = 1000 * view.world_per_pixel * std::max(w, h);
  cam->SetFocalPoint(view.centre_x, view.centre_y, 0);
  cam->SetPosition(view.centre_x, view.centre_y, dist);
  cam->SetViewUp(0, 1, 0);
  cam->SetParallelScale(view.world_per_pixel * h / 2);
  cam->SetClippingRange(dist - 10 * disc_radius, dist + 10 * disc_radius);

  s.grab->SetInput(s.window);
  s.grab->SetInputBufferTypeToRGB();
  s.grab->ReadFrontBufferOff();
  s.grab->ShouldRerenderOff();  // render() renders once, then reads
}

Scene::~Scene() = default;

void Scene::set_frame(const FrameData& frame) {
  Impl& s = *impl_;
  s.material->SetPoints(frame.material);
  vtkPointData* pd = s.material->GetPointData();
  pd->Initialize();
  for (const auto& [name, array] : frame.fields) pd->AddArray(array);
  s.boundary->SetPoints(frame.boundary);
}

vtkImageData* Scene::render(size_t field, const std::string& title) {
  Impl& s = *impl_;
  for (size_t i = 0; i < s.field_actors.size(); ++i) {
    s.field_actors[i]->SetVisibility(i == field);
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
