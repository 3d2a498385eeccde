#include "outline.hpp"

#include "analysis/slip/grid.hpp"

#include <vtkCellArray.h>
#include <vtkPoints.h>

namespace gransph::render {

namespace slip = analysis::slip;

namespace {
constexpr double smoothing_ratio = 1.2;  // h/Δx, the solver's default; the ½ level hardly depends on it
}

vtkSmartPointer<vtkPolyData> material_outline(const DrawData& frame, double spacing) {
  auto out = vtkSmartPointer<vtkPolyData>::New();
  const vtkIdType n = frame.material ? frame.material->GetNumberOfPoints() : 0;
  if (n == 0 || !(spacing > 0)) return out;
  slip::Particles p;
  p.spacing = spacing;
  p.smoothing_length = smoothing_ratio * spacing;
  p.x.resize(static_cast<size_t>(n));
  for (vtkIdType i = 0; i < n; ++i) {
    double x[3];
    frame.material->GetPoint(i, x);
    p.x[static_cast<size_t>(i)] = {x[0], x[1]};
  }
  p.plastic_strain.assign(p.x.size(), 0.0);
  p.displacement.assign(p.x.size(), 0.0);

  vtkNew<vtkPoints> pts;
  vtkNew<vtkCellArray> lines;
  for (const slip::Polyline& line : slip::outline(slip::interpolate(p))) {
    lines->InsertNextCell(static_cast<vtkIdType>(line.points.size()));
    for (const slip::Point& x : line.points) lines->InsertCellPoint(pts->InsertNextPoint(x[0], x[1], 0));
  }
  out->SetPoints(pts);
  out->SetLines(lines);
  return out;
}

}  // namespace gransph::render
