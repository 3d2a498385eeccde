#include "case/release.hpp"

#include <cmath>
#include <unordered_map>

#include <fmt/format.h>

#include "case/terrain.hpp"
#include "core/error.hpp"
#include "reference/analytic.hpp"

namespace gransph {

namespace {
using V3 = Eigen::Vector3d;

// The K₀ geostatic stress at `depth` below the surface, σ_nn = −ρ g_n depth, in the frame of the
// normal n: the column's (geometry.cpp) where n is the frame's y, turned onto the slope elsewhere.
Tensor3 geostatic(double rho, double g_n, double k0, double depth, const V3& n) {
  Tensor3 s = Tensor3::Zero();
  s(1, 1) = -rho * g_n * depth;
  s(0, 0) = s(2, 2) = k0 * s(1, 1);
  if (n.x() == 0.0 && n.z() == 0.0) return s;
  const V3 t1 = (V3::UnitX() - n.x() * n).normalized(), t2 = t1.cross(n);
  Tensor3 Q;
  Q.col(0) = t1, Q.col(1) = n, Q.col(2) = t2;
  return Q * s * Q.transpose();
}

// Sites already laid, hashed by cells of 0.4 Δx: is a new one closer than 0.4 Δx to one of them?
class Crowding {
 public:
  explicit Crowding(double dx) : r_(0.4 * dx) {}
  bool crowded(const V3& x) const {
    const auto c = cell(x);
    for (long i = -1; i <= 1; ++i)
      for (long j = -1; j <= 1; ++j)
        for (long k = -1; k <= 1; ++k) {
          auto it = cells_.find(key(c[0] + i, c[1] + j, c[2] + k));
          if (it == cells_.end()) continue;
          for (const V3& y : it->second)
            if ((x - y).squaredNorm() < r_ * r_) return true;
        }
    return false;
  }
  void add(const V3& x) {
    const auto c = cell(x);
    cells_[key(c[0], c[1], c[2])].push_back(x);
  }

 private:
  std::array<long, 3> cell(const V3& x) const {
    return {std::lround(std::floor(x.x() / r_)), std::lround(std::floor(x.y() / r_)), std::lround(std::floor(x.z() / r_))};
  }
  static long long key(long i, long j, long k) { return ((i * 1000003LL) ^ (j * 998244353LL)) * 31 + k; }
  double r_;
  std::unordered_map<long long, std::vector<V3>> cells_;
};
}  // namespace

template <int Dim>
Particles<Dim> build_release(const Case& c, const Surface& s, Domain& domain, Particles<Dim> p) {
  if constexpr (Dim == 2) {
    throw Error("a bed on a DEM is 3D: set case.dimension = 3");
  } else {
    const double dx = c.particle_spacing;
    const int layers = static_cast<int>(std::ceil(2.0 * c.smoothing_ratio - 1e-9));
    const double m0 = c.density * dx * dx * dx;
    const double th = reference::radians(s.inclination());
    const V3 g(c.gravity * std::sin(th), -c.gravity * std::cos(th), 0.0);
    const double x_end = s.x0() + (s.nx() - 1) * s.spacing(), z_end = s.z0() + (s.nz() - 1) * s.spacing();
    const long i0 = std::lround(std::ceil(s.x0() / dx - 0.5)), i1 = std::lround(std::floor(x_end / dx - 0.5));
    const long k0 = std::lround(std::ceil(s.z0() / dx - 0.5)), k1 = std::lround(std::floor(z_end / dx - 0.5));
    const Tensor3 zero = Tensor3::Zero();
    struct Site {
      V3 x;
      double m;
      V3 n;
    };
    std::vector<Site> dummies;
    std::size_t released = 0;  // material sites laid (p may keep only a share)
    Crowding laid(dx);
    for (long k = k0; k <= k1; ++k)
      for (long i = i0; i <= i1; ++i) {
        const double x = (i + 0.5) * dx, z = (k + 0.5) * dx;
        const double y = s.surface_y(x, z);
        if (std::isnan(y)) continue;
        const V3 n = s.normal_at(x, z), foot(x, y, z);
        const double m = m0 / n.y();
        // The release: the depth normal to the slope, given or down from the DEM to the sliding surface.
        const Eigen::Vector2d map = s.map_of(foot);
        if (inside_polygon(c.release_polygon, map.x(), map.y())) {
          double depth = c.release_depth;
          if (c.release_top) {
            const double top = c.release_top->elevation(map.x(), map.y()), base = s.dem().elevation(map.x(), map.y());
            depth = (top - base) * (s.to_world() * n).y();  // vertical thickness × the normal's vertical part
          }
          const double g_n = -g.dot(n);
          for (int j = 0; (j + 0.5) * dx < depth; ++j) {
            const double d = (j + 0.5) * dx;
            p.add(foot + d * n, m, c.density, geostatic(c.density, g_n, c.k0, depth - d, n), Kind::material);
            ++released;
          }
        }
        for (int j = 0; j < layers; ++j) {
          const V3 at = foot - (j + 0.5) * dx * n;
          if (laid.crowded(at)) continue;
          laid.add(at);
          dummies.push_back({at, m, n});
        }
      }
    if (released == 0)
      throw Error(fmt::format("{}: [release] polygon: holds no particle of the lattice at numerics.particle_spacing = "
                              "{} m; allowed: a release several Δx wide and deep", c.file, dx));
    for (const Site& d : dummies) p.add(d.x, d.m, c.density, zero, Kind::boundary, d.n);
    domain = {s.x0(), x_end, -layers * dx, s.z0(), z_end, layers};
  }
  return p;
}

template Particles<2> build_release<2>(const Case&, const Surface&, Domain&, Particles<2>);
template Particles<3> build_release<3>(const Case&, const Surface&, Domain&, Particles<3>);

}  // namespace gransph
