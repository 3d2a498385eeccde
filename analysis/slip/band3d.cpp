// The 3D failure plane: the band of plastic strain that crosses the mass and the plane through
// its iso-surface (volume.hpp).
#include "analysis/slip/volume.hpp"

#include "reference/analytic.hpp"

#include <Eigen/Dense>

#include <vtkCellArray.h>
#include <vtkIdList.h>

#include <algorithm>
#include <map>
#include <numeric>

namespace gransph::analysis::slip {

PlaneFit fit_plane(const std::vector<Point3>& pts, const std::vector<int>* group, const std::array<double, 9>* normals) {
  PlaneFit out;
  if (pts.size() < 3) return out;
  std::map<int, std::array<double, 4>> centroid;  // per group: sum x, y, z, count
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t q = 0; q < pts.size(); ++q) {
    auto& c = centroid[group ? (*group)[q] : 0];
    for (int a = 0; a < 3; ++a) c[static_cast<std::size_t>(a)] += pts[q][static_cast<std::size_t>(a)], mean[a] += pts[q][static_cast<std::size_t>(a)];
    c[3] += 1;
  }
  mean /= static_cast<double>(pts.size());
  auto offset = [&](std::size_t q) {  // the point about its group's centroid
    const auto& c = centroid[group ? (*group)[q] : 0];
    return Eigen::Vector3d(pts[q][0] - c[0] / c[3], pts[q][1] - c[1] / c[3], pts[q][2] - c[2] / c[3]);
  };
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t q = 0; q < pts.size(); ++q) cov += offset(q) * offset(q).transpose();
  // The normal: the direction of least spread (eigenvalues in increasing order); with the
  // surface's normal tensor, of the two least spread the one the surface faces more.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(cov);
  Eigen::Vector3d n = eigen.eigenvectors().col(0).normalized();
  if (normals) {
    const Eigen::Matrix3d t = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(normals->data());
    const Eigen::Vector3d second = eigen.eigenvectors().col(1).normalized();
    if (second.dot(t * second) > n.dot(t * n)) n = second;
  }
  if (n[1] < 0) n = -n;
  double d2 = 0;
  for (std::size_t q = 0; q < pts.size(); ++q) d2 += std::pow(n.dot(offset(q)), 2);
  out.normal = {n[0], n[1], n[2]};
  out.centroid = {mean[0], mean[1], mean[2]};
  out.rms = std::sqrt(d2 / static_cast<double>(pts.size()));
  return out;
}

namespace {

// The connected parts (6 neighbours) of the nodes where in_band holds: a label per node (-1
// outside the band) and each part's size.
template <class InBand>
std::vector<int> label_parts(const Volume& v, InBand in_band, std::vector<long>& size) {
  std::vector<int> label(v.colour.size(), -1);
  std::vector<std::array<int, 3>> stack;
  static constexpr int step[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int k0 = 0; k0 < v.n[2]; ++k0)
    for (int j0 = 0; j0 < v.n[1]; ++j0)
      for (int i0 = 0; i0 < v.n[0]; ++i0) {
        if (!in_band(i0, j0, k0) || label[v.index(i0, j0, k0)] >= 0) continue;
        const int part = static_cast<int>(size.size());
        size.push_back(0);
        label[v.index(i0, j0, k0)] = part;
        stack.push_back({i0, j0, k0});
        while (!stack.empty()) {
          const auto [i, j, k] = stack.back();
          stack.pop_back();
          ++size.back();
          for (const auto& d : step) {
            const int ii = i + d[0], jj = j + d[1], kk = k + d[2];
            if (!v.valid(ii, jj, kk) || label[v.index(ii, jj, kk)] >= 0 || !in_band(ii, jj, kk)) continue;
            label[v.index(ii, jj, kk)] = part;
            stack.push_back({ii, jj, kk});
          }
        }
      }
  return label;
}

// Of the parts that hold a node on the bed and one of the upper free surface away from the
// edges, the largest; -1 when none does. On the bed: the grid's two layers through the lowest
// material particle and Δx above it (the grid is aligned on it): a particle sunk into the bed
// by a fraction of Δx, as a fast toe's may, leaves the first layer out of the material.
int crossing_part(const Volume& v, const Particles3& p, const std::vector<int>& label, const std::vector<long>& size) {
  double y_bottom = INFINITY;
  for (const Point3& x : p.x) y_bottom = std::min(y_bottom, x[1]);
  const int reach = static_cast<int>(std::ceil(2 * p.smoothing_length / v.step));
  std::vector<char> on_bed(size.size(), 0), on_top(size.size(), 0);
  for (int k = 0; k < v.n[2]; ++k)
    for (int j = 0; j < v.n[1]; ++j)
      for (int i = 0; i < v.n[0]; ++i) {
        const int l = label[v.index(i, j, k)];
        if (l < 0) continue;
        if (v.node(i, j, k)[1] <= y_bottom + 1.5 * v.step) on_bed[static_cast<std::size_t>(l)] = 1;
        if (v.inside(i, j + 1, k)) continue;
        bool flat = true;
        for (int r = 1; r <= reach && flat; ++r)
          flat = v.inside(i - r, j, k) && v.inside(i + r, j, k) && v.inside(i, j, k - r) && v.inside(i, j, k + r);
        if (flat) on_top[static_cast<std::size_t>(l)] = 1;
      }
  int part = -1;
  for (std::size_t l = 0; l < size.size(); ++l)
    if (on_bed[l] && on_top[l] && (part < 0 || size[l] > size[static_cast<std::size_t>(part)])) part = static_cast<int>(l);
  return part;
}

// The connected sheets of a triangle mesh (triangles sharing a point): a sheet per point, the
// lowest point id of the sheet, by union–find.
std::vector<vtkIdType> sheets(vtkPolyData* surface) {
  std::vector<vtkIdType> parent(static_cast<std::size_t>(surface->GetNumberOfPoints()));
  std::iota(parent.begin(), parent.end(), vtkIdType{0});
  auto root = [&](vtkIdType a) {
    while (parent[static_cast<std::size_t>(a)] != a) a = parent[static_cast<std::size_t>(a)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(a)])];
    return a;
  };
  vtkNew<vtkIdList> ids;
  for (vtkIdType t = 0; t < surface->GetNumberOfCells(); ++t) {
    surface->GetCellPoints(t, ids);
    for (vtkIdType q = 1; q < ids->GetNumberOfIds(); ++q) {
      const vtkIdType a = root(ids->GetId(0)), b = root(ids->GetId(q));
      parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
    }
  }
  for (vtkIdType a = 0; a < static_cast<vtkIdType>(parent.size()); ++a) parent[static_cast<std::size_t>(a)] = root(a);
  return parent;
}

// The grid node on the band's side of the grid edge an iso-surface point lies on: the edge runs
// along the axis where the point is off the grid's planes; of its two nodes, the one at or above
// the threshold.
std::size_t band_node(const Volume& v, const Point3& x, double threshold) {
  double f[3];
  int axis = 0;
  for (int a = 0; a < 3; ++a) {
    f[a] = (x[static_cast<std::size_t>(a)] - v.origin[static_cast<std::size_t>(a)]) / v.step;
    if (std::abs(f[a] - std::round(f[a])) > std::abs(f[axis] - std::round(f[axis]))) axis = a;
  }
  int lo[3], hi[3];
  for (int a = 0; a < 3; ++a) lo[a] = hi[a] = static_cast<int>(std::lround(f[a]));
  lo[axis] = std::clamp(static_cast<int>(std::floor(f[axis])), 0, v.n[static_cast<std::size_t>(axis)] - 2), hi[axis] = lo[axis] + 1;
  const std::size_t a = v.index(lo[0], lo[1], lo[2]), b = v.index(hi[0], hi[1], hi[2]);
  return v.plastic_strain[a] >= threshold ? a : b;
}

// Σ over the triangles whose three points are `fitted` of A n nᵀ (n the unit normal, A the
// area): which way the surface faces, whatever its triangles' orientation (a band's two faces
// face opposite ways).
std::array<double, 9> normal_tensor(vtkPolyData* surface, const std::vector<char>& fitted) {
  std::array<double, 9> t{};
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < surface->GetNumberOfCells(); ++c) {
    surface->GetCellPoints(c, ids);
    if (ids->GetNumberOfIds() != 3) continue;
    Eigen::Vector3d x[3];
    bool all = true;
    for (vtkIdType q = 0; q < 3; ++q) {
      all = all && fitted[static_cast<std::size_t>(ids->GetId(q))];
      surface->GetPoint(ids->GetId(q), x[q].data());
    }
    const Eigen::Vector3d n = (x[1] - x[0]).cross(x[2] - x[0]);  // |n| = 2A
    if (!all || n.norm() == 0) continue;
    const Eigen::Matrix3d a = n * n.transpose() / (2 * n.norm());
    for (int e = 0; e < 9; ++e) t[static_cast<std::size_t>(e)] += a(e / 3, e % 3);
  }
  return t;
}

}  // namespace

std::optional<Plane3> crossing_band(const Volume& v, const Particles3& p, vtkPolyData* surface, double threshold) {
  if (v.n[0] < 2 || v.n[1] < 2 || v.n[2] < 2) return std::nullopt;
  auto in_band = [&](int i, int j, int k) { return v.inside(i, j, k) && v.plastic_strain[v.index(i, j, k)] >= threshold; };
  std::vector<long> size;
  const std::vector<int> label = label_parts(v, in_band, size);
  const int part = size.empty() ? -1 : crossing_part(v, p, label, size);
  if (part < 0) return std::nullopt;

  const double support = 2 * p.smoothing_length;
  const int reach = static_cast<int>(std::ceil(support / v.step));
  auto nearest = [&](const Point3& x, int a) {
    return static_cast<int>(std::lround((x[static_cast<std::size_t>(a)] - v.origin[static_cast<std::size_t>(a)]) / v.step));
  };
  auto deep_inside = [&](const Point3& x) {  // no node out of the material within 2h
    const int ci = nearest(x, 0), cj = nearest(x, 1), ck = nearest(x, 2);
    for (int k = ck - reach; k <= ck + reach; ++k)
      for (int j = cj - reach; j <= cj + reach; ++j)
        for (int i = ci - reach; i <= ci + reach; ++i) {
          const Point3 n = v.node(i, j, k);
          if (std::hypot(n[0] - x[0], n[1] - x[1], n[2] - x[2]) < support && !v.inside(i, j, k)) return false;
        }
    return true;
  };
  // The free surface above x: in the grid's column nearest x, the highest node in the material,
  // raised to where the colour function falls to ½ before the node above it.
  auto surface_above = [&](const Point3& x) {
    const int i = std::clamp(nearest(x, 0), 0, v.n[0] - 1), k = std::clamp(nearest(x, 2), 0, v.n[2] - 1);
    for (int j = v.n[1] - 1; j >= 0; --j) {
      if (!v.inside(i, j, k)) continue;
      const double c = v.colour[v.index(i, j, k)], above = j + 1 < v.n[1] ? v.colour[v.index(i, j + 1, k)] : 0.0;
      return v.node(i, j, k)[1] + v.step * (c - 0.5) / std::max(c - above, 1e-12);
    }
    return x[1];
  };
  const std::vector<vtkIdType> sheet = sheets(surface);
  std::vector<char> fitted(static_cast<std::size_t>(surface->GetNumberOfPoints()), 0);
  Plane3 plane;
  double depth = 0;
  for (vtkIdType q = 0; q < surface->GetNumberOfPoints(); ++q) {
    Point3 x;
    surface->GetPoint(q, x.data());
    if (label[band_node(v, x, threshold)] != part) continue;
    depth = std::max(depth, surface_above(x) - x[1]);
    if (!deep_inside(x)) continue;
    fitted[static_cast<std::size_t>(q)] = 1;
    plane.points.push_back(x), plane.sheet_of.push_back(static_cast<int>(sheet[static_cast<std::size_t>(q)]));
  }
  const std::array<double, 9> normals = normal_tensor(surface, fitted);
  const PlaneFit fit = fit_plane(plane.points, &plane.sheet_of, &normals);
  if (std::isnan(fit.rms)) return std::nullopt;
  plane.normal = fit.normal;
  plane.angle_to_bed = std::acos(std::min(1.0, fit.normal[1])) / reference::degree;
  // The plane through the points' centroid, at its z: n·(x − c) = 0 with y = 0, z = c_z.
  plane.bed_x = std::abs(fit.normal[0]) > 1e-12 ? fit.centroid[0] + fit.normal[1] * fit.centroid[1] / fit.normal[0] : NAN;
  plane.rms_distance = fit.rms;
  plane.depth = depth;
  return plane;
}

}  // namespace gransph::analysis::slip
