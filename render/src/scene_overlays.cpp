// Scene's overlays on 2D pictures: the slip surfaces, the initial outline, the bed's frame and
// the panels' labels.
#include "scene_impl.hpp"

#include "reference/analytic.hpp"

#include <algorithm>
#include <cmath>

namespace gransph::render {

using namespace scene_detail;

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
  const double h = s.height, arm = 0.075 * h, th = degrees * reference::degree;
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

}  // namespace gransph::render
