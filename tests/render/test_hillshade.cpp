// The hillshade (render/src/hillshade.hpp) on analytic planes, whose shade is known in closed form:
// for z = z0 + p E + q N, (sin alt − cos alt (p sin az + q cos az)) / sqrt(1 + p² + q²) on every
// cell, the edges too (Horn's gradient is exact on a plane).
#include "hillshade.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace gransph;

namespace {

// 24 × 16 cells of 2 m × 3 m (not square: the two cell sizes must not be mixed up).
Raster plane(double p, double q) {
  Raster r;
  r.columns = 24, r.rows = 16;
  r.geotransform = {500000.0, 2.0, 0.0, 4000048.0, 0.0, -3.0};
  for (int row = 0; row < r.rows; ++row)
    for (int col = 0; col < r.columns; ++col)
      r.z.push_back(300.0 + p * (r.centre_x(col) - 500000.0) + q * (r.centre_y(row) - 4000000.0));
  return r;
}

double closed_form(double p, double q, double az_deg = 315, double alt_deg = 45) {
  const double az = az_deg * M_PI / 180, alt = alt_deg * M_PI / 180;
  return std::max(0.0, (std::sin(alt) - std::cos(alt) * (p * std::sin(az) + q * std::cos(az))) / std::sqrt(1 + p * p + q * q));
}

}  // namespace

TEST_CASE("the hillshade of a plane is its closed form on every cell", "[render][maps][hillshade]") {
  // Level; falling east at 15° and rising north; facing the sun (normal along it: 1); facing away (0).
  const double s = std::sqrt(0.5);
  for (const auto& [p, q, expected] : {std::array<double, 3>{0.0, 0.0, std::sin(M_PI / 4)},
                                       {-std::tan(15 * M_PI / 180), 0.05, NAN},
                                       {0.3, -0.2, NAN},
                                       {s, -s, 1.0},
                                       {-2.0, 2.0, 0.0}}) {
    INFO("p = " << p << ", q = " << q);
    const Raster r = plane(p, q);
    const std::vector<double> shade = render::hillshade(r);
    REQUIRE(shade.size() == r.z.size());
    const double want = std::isnan(expected) ? closed_form(p, q) : expected;
    CHECK(closed_form(p, q) == Approx(want).margin(1e-12));
    for (double v : shade) REQUIRE(v == Approx(want).margin(1e-9));
  }
  // Another sun: from the east, low (the plane falling east at 15° faces it).
  const Raster east = plane(-std::tan(15 * M_PI / 180), 0.0);
  CHECK(render::hillshade(east, 90, 20)[0] == Approx(std::sin(35 * M_PI / 180)).margin(1e-9));
}

TEST_CASE("a hillshade has no value where the DEM has none, and a value beside it", "[render][maps][hillshade]") {
  Raster r = plane(0.3, -0.2);
  r.z[5 * r.columns + 7] = NAN;
  const std::vector<double> shade = render::hillshade(r);
  CHECK(std::isnan(shade[5 * r.columns + 7]));
  CHECK(std::isfinite(shade[5 * r.columns + 8]));
  CHECK(std::isfinite(shade[4 * r.columns + 7]));
  CHECK(shade[12 * r.columns + 20] == Approx(closed_form(0.3, -0.2)).margin(1e-9));  // far from it
}
