// The 3D grid of a frame's fields and its iso-surfaces (volume.hpp).
#include "analysis/slip/volume.hpp"

#include "sph/kernel.hpp"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFlyingEdges3D.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace gransph::analysis::slip {
namespace {

constexpr double max_nodes = 3e7;  // three fields of doubles: ~0.7 GB

// The particles binned in cubes of the kernel's support, in their given order within a cube:
// a node gathers from the 3 × 3 × 3 cubes about its own, always in the same order, so the sums
// are the same bit for bit for any thread count.
struct Bins {
  Point3 origin{};
  double size = 0;
  std::array<int, 3> n{};
  std::vector<int> start, order;
  int cube(int a, double x) const { return std::clamp(static_cast<int>((x - origin[a]) / size), 0, n[a] - 1); }
  std::size_t flat(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * static_cast<std::size_t>(n[1]) + static_cast<std::size_t>(j)) *
               static_cast<std::size_t>(n[0]) + static_cast<std::size_t>(i);
  }
};

Bins bin(const Particles3& p, const Volume& v, double support) {
  Bins b;
  b.origin = v.origin, b.size = support;
  for (int a = 0; a < 3; ++a) b.n[a] = static_cast<int>(std::ceil(v.n[a] * v.step / support)) + 1;
  auto cube_of = [&](const Point3& x) { return b.flat(b.cube(0, x[0]), b.cube(1, x[1]), b.cube(2, x[2])); };
  b.start.assign(static_cast<std::size_t>(b.n[0]) * b.n[1] * b.n[2] + 1, 0);
  b.order.resize(p.x.size());
  for (const Point3& x : p.x) ++b.start[cube_of(x) + 1];
  for (std::size_t c = 1; c < b.start.size(); ++c) b.start[c] += b.start[c - 1];
  std::vector<int> fill(b.start.begin(), b.start.end() - 1);
  for (std::size_t a = 0; a < p.x.size(); ++a) b.order[static_cast<std::size_t>(fill[cube_of(p.x[a])]++)] = static_cast<int>(a);
  return b;
}

// The grid's extent: the particles' bounding box plus the support, in whole steps.
Volume frame_grid(const Particles3& p, double support) {
  Volume v;
  v.step = p.spacing;
  Point3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  for (const Point3& x : p.x)
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], x[a]), hi[a] = std::max(hi[a], x[a]);
  const int pad = static_cast<int>(std::ceil(support / v.step));
  double nodes = 1;
  for (int a = 0; a < 3; ++a) {
    v.origin[a] = lo[a] - pad * v.step;
    nodes *= (v.n[a] = static_cast<int>(std::ceil((hi[a] - lo[a]) / v.step)) + 2 * pad + 1);
  }
  if (nodes > max_nodes)
    throw std::runtime_error(fmt::format("the material spans {:.3g} m × {:.3g} m × {:.3g} m, {} × {} × {} grid nodes "
                                         "at Δx: too many (at most {:.0e})", hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2],
                                         v.n[0], v.n[1], v.n[2], max_nodes));
  return v;
}

}  // namespace

Volume interpolate(const Particles3& p) {
  if (p.x.empty() || !(p.spacing > 0) || !(p.smoothing_length > 0)) return {};
  const double h = p.smoothing_length, support = 2 * h, volume = p.spacing * p.spacing * p.spacing;
  const Kernel kernel(KernelType::cubic_spline, h, 3);  // the solver's (sph/kernel.hpp), support 2h
  Volume v = frame_grid(p, support);
  const Bins b = bin(p, v, support);
  const std::size_t nodes = static_cast<std::size_t>(v.n[0]) * v.n[1] * v.n[2];
  v.colour.assign(nodes, 0.0), v.plastic_strain.assign(nodes, 0.0), v.displacement.assign(nodes, 0.0);
  const long rows = static_cast<long>(v.n[1]) * v.n[2];
#pragma omp parallel for schedule(dynamic, 16)
  for (long row = 0; row < rows; ++row) {
    const int j = static_cast<int>(row % v.n[1]), k = static_cast<int>(row / v.n[1]);
    for (int i = 0; i < v.n[0]; ++i) {
      const Point3 at = v.node(i, j, k);
      const int ci = b.cube(0, at[0]), cj = b.cube(1, at[1]), ck = b.cube(2, at[2]);
      double c = 0, eps = 0, disp = 0;
      for (int kk = std::max(ck - 1, 0); kk <= std::min(ck + 1, b.n[2] - 1); ++kk)
        for (int jj = std::max(cj - 1, 0); jj <= std::min(cj + 1, b.n[1] - 1); ++jj)
          for (int ii = std::max(ci - 1, 0); ii <= std::min(ci + 1, b.n[0] - 1); ++ii) {
            const std::size_t cube = b.flat(ii, jj, kk);
            for (int q = b.start[cube]; q < b.start[cube + 1]; ++q) {
              const auto a = static_cast<std::size_t>(b.order[static_cast<std::size_t>(q)]);
              const double dx = p.x[a][0] - at[0], dy = p.x[a][1] - at[1], dz = p.x[a][2] - at[2];
              const double r2 = dx * dx + dy * dy + dz * dz;
              if (r2 >= support * support) continue;
              const double w = volume * kernel.W<KernelType::cubic_spline>(std::sqrt(r2));
              c += w, eps += w * p.plastic_strain[a], disp += w * p.displacement[a];
            }
          }
      const std::size_t n = v.index(i, j, k);
      v.colour[n] = c;
      if (c > 0) v.plastic_strain[n] = eps / c, v.displacement[n] = disp / c;  // Shepard
    }
  }
  return v;
}

namespace {

// The grid as VTK image data with `field` as its scalars (not copied: the array borrows it).
vtkSmartPointer<vtkImageData> as_image(const Volume& v, const std::vector<double>& field) {
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(v.n[0], v.n[1], v.n[2]);
  image->SetOrigin(v.origin[0], v.origin[1], v.origin[2]);
  image->SetSpacing(v.step, v.step, v.step);
  vtkNew<vtkDoubleArray> values;
  values->SetName("field");
  values->SetArray(const_cast<double*>(field.data()), static_cast<vtkIdType>(field.size()), 1);  // 1: VTK never frees it
  image->GetPointData()->SetScalars(values);
  return image;
}

// Every corner of the grid cell (i, j, k) in the material.
bool material_cell(const Volume& v, int i, int j, int k) {
  for (int c = 0; c < 8; ++c)
    if (!v.inside(i + (c & 1), j + (c >> 1 & 1), k + (c >> 2))) return false;
  return true;
}

}  // namespace

vtkSmartPointer<vtkPolyData> iso_surface(const Volume& v, const std::vector<double>& field, double level) {
  auto out = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkCellArray> triangles;
  out->SetPoints(points), out->SetPolys(triangles);
  if (v.n[0] < 2 || v.n[1] < 2 || v.n[2] < 2) return out;
  vtkNew<vtkFlyingEdges3D> contour;
  contour->SetInputData(as_image(v, field));
  contour->SetValue(0, level);
  contour->ComputeNormalsOff(), contour->ComputeGradientsOff(), contour->ComputeScalarsOff();
  contour->InterpolateAttributesOff();
  contour->Update();
  vtkPolyData* all = contour->GetOutput();
  // A triangle lies in the cell that made it: its centroid tells which. The points of the
  // triangles kept, renumbered in their first use's order.
  std::vector<vtkIdType> renumbered(static_cast<std::size_t>(all->GetNumberOfPoints()), -1);
  vtkNew<vtkIdList> ids;
  for (vtkIdType t = 0; t < all->GetNumberOfCells(); ++t) {
    all->GetCellPoints(t, ids);
    if (ids->GetNumberOfIds() != 3) continue;
    Point3 centre{0, 0, 0};
    for (vtkIdType q = 0; q < 3; ++q) {
      double x[3];
      all->GetPoint(ids->GetId(q), x);
      for (int a = 0; a < 3; ++a) centre[a] += x[a] / 3;
    }
    int cell[3];
    for (int a = 0; a < 3; ++a)
      cell[a] = std::clamp(static_cast<int>(std::floor((centre[a] - v.origin[a]) / v.step)), 0, v.n[a] - 2);
    if (!material_cell(v, cell[0], cell[1], cell[2])) continue;
    vtkIdType kept[3];
    for (vtkIdType q = 0; q < 3; ++q) {
      vtkIdType& r = renumbered[static_cast<std::size_t>(ids->GetId(q))];
      if (r < 0) r = points->InsertNextPoint(all->GetPoint(ids->GetId(q)));
      kept[q] = r;
    }
    triangles->InsertNextCell(3, kept);
  }
  return out;
}

}  // namespace gransph::analysis::slip
