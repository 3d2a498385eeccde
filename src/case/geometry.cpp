#include "case/geometry.hpp"

#include <cmath>
#include <limits>

namespace gransph {

namespace {
constexpr double deg = M_PI / 180.0;
constexpr double inf = std::numeric_limits<double>::infinity();

Tensor3 stress(double sigma_v, double k0) {
  Tensor3 s = Tensor3::Zero();
  s(1, 1) = sigma_v;
  s(0, 0) = s(2, 2) = k0 * sigma_v;
  return s;
}

// Lattice sites (i + ½, j + ½, k + ½) Δx; `k` is ignored in 2D.
template <int Dim>
Vec<Dim> site(double dx, double i, double j, double k = 0.0) {
  if constexpr (Dim == 2) return Vec<2>((i + 0.5) * dx, (j + 0.5) * dx);
  else return Vec<3>((i + 0.5) * dx, (j + 0.5) * dx, (k + 0.5) * dx);
}

template <int Dim>
Vec<Dim> unit(int axis, double sign) {
  Vec<Dim> n = Vec<Dim>::Zero();
  n[axis] = sign;
  return n;
}
}  // namespace

template <int Dim>
Particles<Dim> build_particles(const Case& c, Domain& domain) {
  using V = Vec<Dim>;
  const double dx = c.particle_spacing;
  const double m = c.density * std::pow(dx, Dim);
  const int layers = static_cast<int>(std::ceil(2.0 * c.smoothing_ratio - 1e-9));
  const int nw = static_cast<int>(std::lround(c.width / dx));
  const int nh = static_cast<int>(std::lround(c.height / dx));
  // Across (3D): the slices k of the bed [0, nb), and of the box column [k0, k0 + nd).
  const int nb = Dim == 3 ? static_cast<int>(std::lround(c.bed_width / dx)) : 1;
  const int nd = Dim == 3 ? static_cast<int>(std::lround(c.depth / dx)) : 1;
  const int k0 = (nb - nd) / 2;
  const int kz = Dim == 3 ? 1 : 0;  // 0 in 2D: the k loops below run once
  Particles<Dim> p;
  const Tensor3 zero = Tensor3::Zero();

  if (c.setup_kind == Setup::simple_shear) {
    const Tensor3 s0 = stress(-c.shear_pressure, c.shear_k0);
    const int nk = Dim == 3 ? nd : 1;
    for (int k = 0; k < nk; ++k)
      for (int j = 0; j < nh; ++j)
        for (int i = 0; i < nw; ++i) p.add(site<Dim>(dx, i, j, k), m, c.density, s0, Kind::material);
    // A frame of dummy particles that moves with the prescribed field, so every material
    // particle has a full kernel support (in 3D the frame wraps the block across too).
    for (int k = -layers * kz; k < nk + layers * kz; ++k)
      for (int j = -layers; j < nh + layers; ++j)
        for (int i = -layers; i < nw + layers; ++i)
          if (i < 0 || i >= nw || j < 0 || j >= nh || k < 0 || k >= nk)
            p.add(site<Dim>(dx, i, j, k), m, c.density, s0, Kind::boundary);
    domain = {-layers * dx, (nw + layers) * dx, -layers * dx, -inf, inf, layers};
    return p;
  }

  // Column with the K₀ geostatic stress, depth measured normal to the bed (g_n = g cos θ).
  const double g_n = c.gravity * std::cos(c.inclination * deg);
  const int nbed = static_cast<int>(std::lround(c.length / dx));
  const bool cylinder = c.column_shape == ColumnShape::cylinder;
  // The cylinder's axis: the middle of the bed; the box starts at the back wall.
  const auto [x_axis, z_axis] = cylinder_axis(c);
  const int i_first = cylinder ? static_cast<int>(std::floor((x_axis - c.radius) / dx)) : 0;
  const int i_last = cylinder ? static_cast<int>(std::ceil((x_axis + c.radius) / dx)) : nw;
  const int k_first = cylinder ? 0 : k0, k_last = cylinder ? nb : k0 + nd;
  for (int k = Dim == 3 ? k_first : 0; k < (Dim == 3 ? k_last : 1); ++k)
    for (int j = 0; j < nh; ++j)
      for (int i = i_first; i < i_last; ++i) {
        const V x = site<Dim>(dx, i, j, k);
        if constexpr (Dim == 3)
          if (cylinder && std::hypot(x.x() - x_axis, x.z() - z_axis) > c.radius) continue;
        p.add(x, m, c.density, stress(-c.density * g_n * (c.height - x.y()), c.k0), Kind::material);
      }
  const int nwall = static_cast<int>(std::ceil(c.wall_height / dx - 1e-9));
  const bool back_wall = !cylinder;
  const bool side_walls = Dim == 3 && c.side_walls;
  const int bed_end = c.front_wall ? nw + layers : nbed;
  const int bed_begin = back_wall ? -layers : 0;
  // Across: the bed's slices, widened under the side walls.
  const int k_lo = Dim == 3 ? (side_walls ? -layers : 0) : 0, k_hi = Dim == 3 ? (side_walls ? nb + layers : nb) : 1;
  // Bed under the back wall, the column and the run-out; then the walls above it.
  for (int k = k_lo; k < k_hi; ++k)
    for (int j = -layers; j < 0; ++j)
      for (int i = bed_begin; i < bed_end; ++i)
        p.add(site<Dim>(dx, i, j, k), m, c.density, zero, Kind::boundary, unit<Dim>(1, 1.0));
  if (back_wall)
    for (int k = k_lo; k < k_hi; ++k)
      for (int j = 0; j < nwall; ++j)
        for (int i = -layers; i < 0; ++i)
          p.add(site<Dim>(dx, i, j, k), m, c.density, zero, Kind::boundary, unit<Dim>(0, 1.0));
  if (c.front_wall)
    for (int k = k_lo; k < k_hi; ++k)
      for (int j = 0; j < nwall; ++j)
        for (int i = nw; i < nw + layers; ++i)
          p.add(site<Dim>(dx, i, j, k), m, c.density, zero, Kind::boundary, unit<Dim>(0, -1.0));
  if constexpr (Dim == 3) {
    if (side_walls)
      for (int side = 0; side < 2; ++side)
        for (int k = side ? nb : -layers; k < (side ? nb + layers : 0); ++k)
          for (int j = 0; j < nwall; ++j)
            for (int i = 0; i < (c.front_wall ? nw : bed_end); ++i)
              p.add(site<Dim>(dx, i, j, k), m, c.density, zero, Kind::boundary, unit<Dim>(2, side ? -1.0 : 1.0));
  }
  const double zmin = Dim == 3 ? (side_walls ? -layers * dx : 0.0) : -inf;
  const double zmax = Dim == 3 ? (side_walls ? (nb + layers) * dx : nb * dx) : inf;
  domain = {bed_begin * dx, bed_end * dx, -layers * dx, zmin, zmax, layers};
  return p;
}

template Particles<2> build_particles<2>(const Case&, Domain&);
template Particles<3> build_particles<3>(const Case&, Domain&);

}  // namespace gransph
