// The hillshade of a DEM: how brightly a sun at (azimuth, altitude) lights each cell, by Horn's
// (1981) gradient, as `gdaldem hillshade` computes it (its defaults: azimuth 315° — the sun in the
// north-west — and altitude 45°, z factor 1, map units in metres).
#pragma once

#include "bed/raster.hpp"

#include <vector>

namespace gransph::render {

// Per cell of `dem` (as Raster::z, row by row from the north): max(0, n·s), n the surface's upward
// unit normal from Horn's 3 × 3 gradient, s the unit vector towards the sun (azimuth clockwise from
// north). For a slope p = ∂z/∂E, q = ∂z/∂N:
//   (sin alt − cos alt (p sin az + q cos az)) / sqrt(1 + p² + q²);
// gdaldem's byte is 1 + 254 × this (0 its no-data): measured on the Jacksboro DEM's 73 × 35 cells,
// within 0.5 of gdaldem's bytes (its rounding) but on the outer cells. There the window takes the
// grid extended linearly (2 z0 − z1), exact on a plane (gdaldem -compute_edges differs there by up
// to 34 of 254; the map pictures read the DEM a cell beyond the map where it has one). A neighbour
// without data takes the centre's value; NaN where the cell itself has no data.
std::vector<double> hillshade(const Raster& dem, double azimuth_deg = 315.0, double altitude_deg = 45.0);

}  // namespace gransph::render
