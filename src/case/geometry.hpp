#pragma once
// Geometry builders: particles of a case on a square (cubic) lattice in the bed-aligned frame
// (x along the bed from the back wall, y normal to it, z across it in 3D), with the initial stress.
#include <cmath>
#include <utility>

#include "case/case.hpp"
#include "particles/particles.hpp"

namespace gransph {

struct Domain {
  double xmin, xmax, ymin;  // material beyond these has left the domain (bed frame)
  double zmin, zmax;        // 3D: across the bed (−∞, ∞ in 2D)
  int boundary_layers;      // dummy layers, enough to fill the kernel support
};

// Collapse: a column [0, width] × [0, height] (× [z₀, z₀ + depth] in 3D, in the middle of the
// bed's width; or a cylinder of column.radius in the middle of the bed, without walls) at rest
// with the K₀ geostatic stress (METHOD.md §4), a bed of dummy layers under [−layers·Δx, length]
// (× [0, bed.width]), a back wall (and optionally a front wall; in 3D side walls along both edges).
// Simple shear: a block [0, width] × [0, height] (× [0, depth]) with confining stress, framed by
// dummy layers.
template <int Dim>
Particles<Dim> build_particles(const Case& c, Domain& domain);

// A cylinder's axis (x, z) in the bed frame: the middle of the bed.
inline std::pair<double, double> cylinder_axis(const Case& c) {
  const double dx = c.particle_spacing;
  return {0.5 * std::lround(c.length / dx) * dx, 0.5 * std::lround(c.bed_width / dx) * dx};
}

}  // namespace gransph
