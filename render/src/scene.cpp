#include "scene_impl.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace gransph::render {

using namespace scene_detail;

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

namespace {

// Panel k of a 2D scene: its renderer, boundary and material discs, slip lines, outline and camera.
void add_panel_2d(Scene::Impl& s, int k, const View2D& view, double disc_radius, const std::vector<FieldStyle>& fields,
                  const std::vector<vtkSmartPointer<vtkLookupTable>>& luts, float line_px) {
  const int n_panels = static_cast<int>(s.panels.size()), h = view.height;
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

}  // namespace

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
  for (int k = 0; k < n_panels; ++k) add_panel_2d(s, k, view, disc_radius, fields, luts, line_px);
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

void Scene::set_frame(const DrawData& frame, int panel) {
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
