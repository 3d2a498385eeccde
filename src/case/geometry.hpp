#pragma once
// Geometry builders: particles of a case on a square lattice in the bed-aligned frame (x along
// the bed from the back wall, y normal to it), with the initial stress.
#include "case/case.hpp"
#include "particles/particles.hpp"

namespace gransph {

struct Domain {
  double xmin, xmax, ymin;  // material beyond these has left the domain (bed frame)
  int boundary_layers;      // dummy layers, enough to fill the kernel support
};

// Collapse: a column [0, width] × [0, height] at rest with the K₀ geostatic stress (METHOD.md §4),
// a bed of dummy layers under [−layers·Δx, length], a back wall (and optionally a front wall).
// Simple shear: a block [0, width] × [0, height] with confining stress, framed by dummy layers.
Particles build_particles(const Case& c, Domain& domain);

}  // namespace gransph
