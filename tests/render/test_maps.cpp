// `gransph render --map` (render/src/map_picture.hpp) on a run made here: a DEM of an analytic
// plane (its hillshade uniform and known in closed form), a deposit in a disc, the release a
// square. The picture holds the hillshade's grey away from the deposit, the map's colour over it
// under the deposit, the release's blue outline, the background outside the map, a scale bar of a
// round length and a north arrow; bad input is one line naming the file.
#include "scenes.hpp"

#include "colour_maps.hpp"
#include "map_picture.hpp"

#include <catch2/catch.hpp>
#include <fmt/format.h>

#include <cmath>
#include <fstream>

namespace fs = std::filesystem;
using namespace gransph;
using namespace gransph::render;
using namespace gransph::render::testing;

namespace {

constexpr double e0 = 500000.0, n0 = 4000030.0;  // the grids' north-west corner; 60 × 30 cells of 1 m
constexpr double p_slope = -0.268, q_slope = 0.05;  // the plane: ∂z/∂E, ∂z/∂N
constexpr double deposit_e = e0 + 40, deposit_n = n0 - 15, deposit_r = 8;  // a disc, 0.8 m deep in its middle

Raster grid() {
  Raster r;
  r.columns = 60, r.rows = 30;
  r.geotransform = {e0, 1.0, 0.0, n0, 0.0, -1.0};
  return r;
}

// A run's folder: run.json, the DEM beside its case file, maps/deposit_depth.tif and arrival_time.tif.
void write_run(const fs::path& dir) {
  const Raster g = grid();
  std::vector<double> dem, depth, arrival;
  for (int row = 0; row < g.rows; ++row)
    for (int col = 0; col < g.columns; ++col) {
      const double e = g.centre_x(col), n = g.centre_y(row);
      dem.push_back(100 + p_slope * (e - e0) + q_slope * (n - n0));
      const double r2 = (std::pow(e - deposit_e, 2) + std::pow(n - deposit_n, 2)) / (deposit_r * deposit_r);
      depth.push_back(r2 < 1 ? 0.8 * (1 - r2) : 0.0);
      arrival.push_back(e < e0 + 30 ? 0.1 * (e - e0) : NAN);  // reached the western half only
    }
  fs::create_directories(dir / "maps");
  write_geotiff(dir / "dem.tif", g, dem, "elevation");
  write_geotiff(dir / "maps" / "deposit_depth.tif", g, depth, "deposit depth");
  write_geotiff(dir / "maps" / "arrival_time.tif", g, arrival, "arrival time");
  std::ofstream(dir / "run.json") << fmt::format(
      R"({{"case_file": "{}", "simulated_time": 5.0,
  "case": {{"case": {{"name": "plane"}}, "release": {{"polygon": [[{e}, {s}], [{w}, {s}], [{w}, {n}], [{e}, {n}]]}}}},
  "georeferencing": {{"dem_file": "dem.tif", "crs_name": ""}}}})",
      (dir / "plane.toml").string(), fmt::arg("e", e0 + 5), fmt::arg("w", e0 + 15), fmt::arg("s", n0 - 20),
      fmt::arg("n", n0 - 10));
}

Options map_options(const fs::path& dir, std::vector<std::string> maps) {
  Options o = options_for(dir, 800, 450);
  o.maps = std::move(maps);
  return o;
}

// A pixel within `radius` of map point (E, N) as close as `tolerance` to `rgb` (0..1).
bool near_colour(vtkImageData* image, const View2D& v, double e, double n, const std::array<double, 3>& rgb,
                 int radius, int tolerance) {
  const auto at = v.to_pixel(e - e0, n - (n0 - 30));
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx)
      if (distance(pixel(image, at[0] + dx, at[1] + dy), rgb.data()) <= tolerance) return true;
  return false;
}

}  // namespace

TEST_CASE("a hazard map is drawn over the DEM's hillshade with the release, a scale bar and a north arrow",
          "[render][maps]") {
  TempDir tmp;
  write_run(tmp.path);
  REQUIRE(run(map_options(tmp.path, {"deposit_depth", "arrival_time"})) == 0);
  const fs::path png = tmp.path / "png" / "maps" / "plane_deposit_depth.png";
  REQUIRE(fs::exists(png));
  REQUIRE(fs::exists(tmp.path / "png" / "maps" / "plane_arrival_time.png"));
  const auto image = read_png(png);
  const View2D v = fit_view({0, 60, 0, 30}, 0.0, 800, 450);  // as draw_map frames the map's 60 m × 30 m

  // Away from the deposit: the plane's hillshade, one grey (a uniform shade: 60 + 180 s).
  const double s = (std::sin(M_PI / 4) - std::cos(M_PI / 4) * (p_slope * std::sin(7 * M_PI / 4) + q_slope * std::cos(7 * M_PI / 4))) /
                   std::sqrt(1 + p_slope * p_slope + q_slope * q_slope);
  const double grey = (60 + 180 * s) / 255;
  for (const auto& [e, n] : {std::array<double, 2>{52.5, 25.5}, {25.5, 4.5}, {0.5, 29.5}, {59.5, 0.5}}) {
    INFO("E0 + " << e << ", N0 - " << n);
    CHECK(distance(pixel(image, v.to_pixel(e, 30 - n)[0], v.to_pixel(e, 30 - n)[1]), std::array<double, 3>{grey, grey, grey}.data()) <= 1);
  }
  // The deposit's middle cell (0.794 m deep; the colours span 0 to 1 m): 65 % of its colour over the grey.
  const auto lut = make_lookup_table(ColourMap::ylorrd, 0.0, 1.0, false);
  double c[3];
  lut->GetColor(0.8 * (1 - 0.5 / 64), c);
  const std::array<double, 3> blend{0.35 * grey + 0.65 * c[0], 0.35 * grey + 0.65 * c[1], 0.35 * grey + 0.65 * c[2]};
  const auto middle = pixel(image, v.to_pixel(40.5, 15.5)[0], v.to_pixel(40.5, 15.5)[1]);
  INFO("deposit's middle: " << middle[0] << " " << middle[1] << " " << middle[2]);
  CHECK(distance(middle, blend.data()) <= 2);
  CHECK(middle[0] - middle[2] > 60);  // red, not grey
  // The release's outline (its west edge), and the background outside the map.
  CHECK(near_colour(image, v, e0 + 5, n0 - 15, release_rgb, 2, 12));
  CHECK(distance(pixel(image, v.to_pixel(-1.2, 15)[0], v.to_pixel(-1.2, 15)[1]), background_rgb.data()) == 0);

  // The scale bar bottom left: a round length (10 m here), as long in pixels as it says.
  const double bar_m = scale_bar_length(0.16 * 800 * v.world_per_pixel);
  CHECK(bar_m == 10.0);
  long longest = 0;
  for (int y = 15; y < 26; ++y) {
    long dark = 0;
    for (int x = 0; x < 400; ++x) dark += distance(pixel(image, x, y), std::array<double, 3>{0.12, 0.12, 0.12}.data()) < 40;
    longest = std::max(longest, dark);
  }
  CHECK(std::abs(longest - bar_m / v.world_per_pixel) < 4);
  // The north arrow bottom right: a filled head (about 150 px) over a shaft.
  long arrow = 0;
  for (int y = 0; y < 60; ++y)
    for (int x = 700; x < 800; ++x) arrow += distance(pixel(image, x, y), std::array<double, 3>{0.12, 0.12, 0.12}.data()) < 40;
  CHECK(arrow > 150);

  // Arrival times: 0 is a time (coloured: the western half), no-data is transparent (the eastern).
  const auto arrival = read_png(tmp.path / "png" / "maps" / "plane_arrival_time.png");
  const auto west = pixel(arrival, v.to_pixel(10.5, 4.5)[0], v.to_pixel(10.5, 4.5)[1]);
  const auto viridis = make_lookup_table(ColourMap::viridis, 0.0, 3.0, false);  // 0 .. round_top(2.95)
  viridis->GetColor(1.05, c);
  const std::array<double, 3> west_blend{0.35 * grey + 0.65 * c[0], 0.35 * grey + 0.65 * c[1], 0.35 * grey + 0.65 * c[2]};
  CHECK(distance(west, west_blend.data()) <= 2);
  CHECK(distance(pixel(arrival, v.to_pixel(45.5, 4.5)[0], v.to_pixel(45.5, 4.5)[1]), std::array<double, 3>{grey, grey, grey}.data()) <= 1);
}

TEST_CASE("the colour range of a map ends on a round value", "[render][maps]") {
  CHECK(round_top(2.489) == Approx(2.5));
  CHECK(round_top(11.46) == Approx(12.5));
  CHECK(round_top(22.67) == Approx(25));
  CHECK(round_top(240) == Approx(250));
  CHECK(round_top(0.8) == Approx(1.0));
  CHECK(round_top(3.0) == Approx(3.0));
  CHECK(round_top(0.0) == 1.0);
}

TEST_CASE("bad input to --map is one line naming the file and what to do", "[render][maps][input]") {
  TempDir tmp;
  write_run(tmp.path);
  const fs::path rj = tmp.path / "run.json";
  SECTION("a map that is not there") {
    fs::remove(tmp.path / "maps" / "arrival_time.tif");
    const std::string e = error_of(map_options(tmp.path, {"arrival_time"}));
    CHECK_THAT(e, Catch::Contains("arrival_time.tif") && Catch::Contains("no such file"));
  }
  SECTION("a run without maps") {
    fs::remove_all(tmp.path / "maps");
    const std::string e = error_of(map_options(tmp.path, {"deposit_depth"}));
    CHECK_THAT(e, Catch::Contains((tmp.path / "maps").string()) && Catch::Contains("wrote no hazard maps"));
  }
  SECTION("a DEM that is not where run.json says, nor beside the case file") {
    fs::rename(tmp.path / "dem.tif", tmp.path / "moved.tif");
    const std::string e = error_of(map_options(tmp.path, {"deposit_depth"}));
    CHECK_THAT(e, Catch::Contains("run.json") && Catch::Contains("dem.tif") && Catch::Contains("--dem FILE"));
    Options o = map_options(tmp.path, {"deposit_depth"});
    o.dem = (tmp.path / "moved.tif").string();  // --dem finds it
    CHECK(run(o) == 0);
    o.dem = (tmp.path / "nope.tif").string();
    CHECK_THAT(error_of(o), Catch::Contains("--dem") && Catch::Contains("nope.tif"));
  }
  SECTION("a run that did not stand on a DEM") {
    std::ofstream(rj) << R"({"case": {"case": {"name": "plane"}}, "simulated_time": 1.0})";
    CHECK_THAT(error_of(map_options(tmp.path, {"deposit_depth"})), Catch::Contains("not a run on a DEM"));
  }
  SECTION("no run.json") {
    fs::remove(rj);
    CHECK_THAT(error_of(map_options(tmp.path, {"deposit_depth"})), Catch::Contains("run.json"));
  }
  SECTION("the frames' flags") {
    Options o = map_options(tmp.path, {"deposit_depth"});
    o.slip = true;
    CHECK_THAT(error_of(o), Catch::Contains("--slip") && Catch::Contains("--map"));
  }
  CHECK_FALSE(fs::exists(tmp.path / "png" / "maps" / "plane_arrival_time.png"));
}
