#include "case/geometry.hpp"

#include <cmath>

namespace gransph {

namespace {
constexpr double deg = M_PI / 180.0;

Tensor3 stress(double sigma_v, double k0) {
  Tensor3 s = Tensor3::Zero();
  s(1, 1) = sigma_v;
  s(0, 0) = s(2, 2) = k0 * sigma_v;
  return s;
}
}  // namespace

Particles build_particles(const Case& c, Domain& domain) {
  const double dx = c.particle_spacing;
  const double m = c.density * std::pow(dx, dim);
  const int layers = static_cast<int>(std::ceil(2.0 * c.smoothing_ratio - 1e-9));
  const int nw = static_cast<int>(std::lround(c.width / dx));
  const int nh = static_cast<int>(std::lround(c.height / dx));
  Particles p;
  auto at = [dx](double i, double j) { return Vec((i + 0.5) * dx, (j + 0.5) * dx); };

  if (c.setup == "simple_shear") {
    const Tensor3 s0 = stress(-c.shear_pressure, c.shear_k0);
    for (int j = 0; j < nh; ++j)
      for (int i = 0; i < nw; ++i) p.add(at(i, j), m, c.density, s0, Kind::material);
    // A frame of dummy particles that moves with the prescribed field, so every material
    // particle has a full kernel support.
    for (int j = -layers; j < nh + layers; ++j)
      for (int i = -layers; i < nw + layers; ++i)
        if (i < 0 || i >= nw || j < 0 || j >= nh) p.add(at(i, j), m, c.density, s0, Kind::boundary);
    domain = {-layers * dx, (nw + layers) * dx, -layers * dx, layers};
    return p;
  }

  // Column with the K₀ geostatic stress, depth measured normal to the bed (g_n = g cos θ).
  const double g_n = c.gravity * std::cos(c.inclination * deg);
  for (int j = 0; j < nh; ++j)
    for (int i = 0; i < nw; ++i) {
      const Vec x = at(i, j);
      p.add(x, m, c.density, stress(-c.density * g_n * (c.height - x.y()), c.k0), Kind::material);
    }
  const int nbed = static_cast<int>(std::lround(c.length / dx));
  const int nwall = static_cast<int>(std::ceil(c.wall_height / dx - 1e-9));
  const int bed_end = c.front_wall ? nw + layers : nbed;
  const Tensor3 zero = Tensor3::Zero();
  // Bed under the back wall, the column and the run-out; then the walls above it.
  for (int j = -layers; j < 0; ++j)
    for (int i = -layers; i < bed_end; ++i) p.add(at(i, j), m, c.density, zero, Kind::boundary, Vec(0, 1));
  for (int j = 0; j < nwall; ++j)
    for (int i = -layers; i < 0; ++i) p.add(at(i, j), m, c.density, zero, Kind::boundary, Vec(1, 0));
  if (c.front_wall)
    for (int j = 0; j < nwall; ++j)
      for (int i = nw; i < nw + layers; ++i) p.add(at(i, j), m, c.density, zero, Kind::boundary, Vec(-1, 0));
  domain = {-layers * dx, bed_end * dx, -layers * dx, layers};
  return p;
}

}  // namespace gransph
