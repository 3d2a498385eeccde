#pragma once
// Geometry builders: particles of a case on a square (cubic) lattice laid on the bed (along it
// from the back wall, normal to it, and across it in 3D), with the initial stress; positions in
// the computational frame of the Bed (bed/bed.hpp).
#include <cmath>
#include <utility>

#include "bed/bed.hpp"
#include "case/case.hpp"
#include "particles/particles.hpp"
#include "reference/analytic.hpp"

namespace gransph {

struct Domain {
  double smin, smax, nmin;  // material beyond these (arc length, height: Bed::local) has left the domain
  double zmin, zmax;        // 3D: across the bed (−∞, ∞ in 2D)
  int boundary_layers;      // dummy layers, enough to fill the kernel support
};

// Collapse: a column [0, width] × [0, height] (× [z₀, z₀ + depth] in 3D, in the middle of the
// bed's width; or a cylinder of column.radius in the middle of the bed, without walls) at rest
// with the K₀ geostatic stress (docs/method.md §4), a bed of dummy layers under [−layers·Δx, length]
// (× [0, bed.width]), a back wall (and optionally a front wall; in 3D side walls along both edges).
// Simple shear: a block [0, width] × [0, height] (× [0, depth]) with confining stress, framed by
// dummy layers. Every particle goes through p.add in the serial order: `p` (empty) may carry a
// `keep` filter, so that a rank stores only its share (Particles::keep, parallel/slabs.hpp).
template <int Dim>
Particles<Dim> build_particles(const Case& c, const Bed& bed, Domain& domain, Particles<Dim> p = {});

// A cylinder's axis (s, z) on the bed: the middle of it.
inline std::pair<double, double> cylinder_axis(const Case& c) {
  const double dx = c.particle_spacing;
  return {0.5 * std::lround(c.length / dx) * dx, 0.5 * std::lround(c.bed_width / dx) * dx};
}

}  // namespace gransph
