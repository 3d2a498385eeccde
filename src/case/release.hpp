#pragma once
// The builder on a DEM (3D): the release's material and the bed's dummy layers, both laid along the
// surface's normal (bed/surface.hpp) from a square lattice of its mean plane's frame.
#include "bed/surface.hpp"
#include "case/case.hpp"
#include "case/geometry.hpp"
#include "particles/particles.hpp"

namespace gransph {

// Columns (i + ½, k + ½) Δx of the frame's lattice: on each, the point p of the surface under it and
// the normal n there. Dummies at p − (j + ½) Δx n, j < layers (a site closer than 0.4 Δx to one
// laid already is left out: where the ground is concave the layers converge); the release's
// material at p + (j + ½) Δx n while inside its depth, where p's map point lies in release.polygon,
// with the K₀ geostatic stress of the depth above it normal to the slope (as the column's). Each
// particle carries the mass of its volume, ρ Δx³ / n_y (the columns stand Δx apart in the frame,
// Δx / n_y along a surface that leans against it). Every particle goes through p.add in the serial
// order (`p` may carry a keep filter, as build_particles's).
template <int Dim>
Particles<Dim> build_release(const Case& c, const Surface& s, Domain& domain, Particles<Dim> p = {});

}  // namespace gransph
