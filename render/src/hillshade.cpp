#include "hillshade.hpp"

#include <algorithm>
#include <cmath>

#include "reference/analytic.hpp"

namespace gransph::render {

namespace {

// z at (col, row), the grid extended linearly beyond its edges (2 z0 − z1 along the row or the
// column): exact on a plane.
double extended(const Raster& dem, int col, int row) {
  if (col < 0) return 2 * extended(dem, 0, row) - extended(dem, 1, row);
  if (col >= dem.columns) return 2 * extended(dem, dem.columns - 1, row) - extended(dem, dem.columns - 2, row);
  if (row < 0) return 2 * extended(dem, col, 0) - extended(dem, col, 1);
  if (row >= dem.rows) return 2 * extended(dem, col, dem.rows - 1) - extended(dem, col, dem.rows - 2);
  return dem.at(col, row);
}

}  // namespace

std::vector<double> hillshade(const Raster& dem, double azimuth_deg, double altitude_deg) {
  const double az = reference::radians(azimuth_deg), alt = reference::radians(altitude_deg);
  const double ex = 1.0 / (8.0 * dem.cell_x()), ny = 1.0 / (8.0 * dem.cell_y());
  std::vector<double> out(dem.z.size(), NAN);
  if (dem.columns < 2 || dem.rows < 2) return out;
  for (int row = 0; row < dem.rows; ++row)
    for (int col = 0; col < dem.columns; ++col) {
      const double e = dem.at(col, row);
      if (std::isnan(e)) continue;
      // The 3 × 3 window, w[1 + dr][1 + dc] (dr down = south, dc right = east); a neighbour
      // without data takes the centre's value (as gdaldem).
      double w[3][3];
      for (int dr = -1; dr <= 1; ++dr)
        for (int dc = -1; dc <= 1; ++dc) {
          const double v = extended(dem, col + dc, row + dr);
          w[1 + dr][1 + dc] = std::isnan(v) ? e : v;
        }
      const double p = ((w[0][2] + 2 * w[1][2] + w[2][2]) - (w[0][0] + 2 * w[1][0] + w[2][0])) * ex;  // ∂z/∂E
      const double q = ((w[0][0] + 2 * w[0][1] + w[0][2]) - (w[2][0] + 2 * w[2][1] + w[2][2])) * ny;  // ∂z/∂N
      const double lit = (std::sin(alt) - std::cos(alt) * (p * std::sin(az) + q * std::cos(az))) / std::sqrt(1 + p * p + q * q);
      out[static_cast<std::size_t>(row) * dem.columns + col] = std::max(0.0, lit);
    }
  return out;
}

}  // namespace gransph::render
