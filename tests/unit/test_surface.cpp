// The Bed seam on a DEM (bed/surface.hpp): an analytic surface written as GeoTIFF and read back
// through GDAL; its frame, its queries, the dummy layers laid along its normal (no two closer than
// 0.4 Δx, no gap in a layer over 0.85 Δx), and the errors of bed.surface_file and [release].
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>

#include "bed/bed.hpp"
#include "bed/raster.hpp"
#include "case/case.hpp"
#include "case/geometry.hpp"
#include "core/error.hpp"

using namespace gransph;
using Catch::Contains;
namespace fs = std::filesystem;

namespace {
const double no_data = std::numeric_limits<double>::quiet_NaN();

fs::path dir() {
  const fs::path d = fs::temp_directory_path() / "gransph_surface_unit";
  fs::create_directories(d);
  return d;
}

// A raster of z(E, N) on cells of `cell` m, its north-west corner at (e0, n0).
fs::path write_dem(const std::string& name, int columns, int rows, double cell, double e0, double n0,
                   const std::function<double(double, double)>& z) {
  Raster r;
  r.columns = columns, r.rows = rows;
  r.geotransform = {e0, cell, 0.0, n0, 0.0, -cell};
  std::vector<double> v;
  for (int row = 0; row < rows; ++row)
    for (int col = 0; col < columns; ++col) v.push_back(z(r.centre_x(col), r.centre_y(row)));
  const fs::path path = dir() / name;
  write_geotiff(path, r, v, "elevation");
  return path;
}

std::string terrain_case(const std::string& dem, const std::string& bed_extra = "", const std::string& release =
                             "polygon = [[1000.1, 2000.1], [1000.2, 2000.1], [1000.2, 2000.2], [1000.1, 2000.2]]\ndepth = 0.04") {
  return R"(
[case]
dimension = 3
[material]
density = 1500.0
youngs_modulus = 1.0e6
poisson_ratio = 0.3
friction_angle = 30.0
[bed]
surface_file = ")" + dem + "\"\n" + bed_extra + R"(
condition = "friction"
friction_angle = 20.0
[release]
)" + release + R"(
[numerics]
particle_spacing = 0.01
)";
}

std::string error_of(const std::string& text) {
  try {
    load_case_from_string(text, (dir() / "t.toml").string());
  } catch (const CaseError& e) {
    return e.what();
  }
  return "";
}

double plane(double e, double th_deg) { return -std::tan(th_deg * M_PI / 180.0) * (e - 1000.0); }
}  // namespace

TEST_CASE("a DEM of an inclined plane: its frame is the straight bed's, its queries the coordinates", "[bed][surface]") {
  const fs::path dem = write_dem("plane25.tif", 60, 40, 0.01, 1000.0, 2000.4, [](double e, double) { return plane(e, 25.0); });
  const Case c = load_case_from_string(terrain_case(dem.string()), (dir() / "t.toml").string());
  const Bed& bed = *c.bed;
  REQUIRE(bed.surface());
  CHECK(bed.frame_inclination() == Approx(25.0).epsilon(1e-9));
  // bed.inclination keeps what the file said (nothing); the resolved case shows the surface's.
  CHECK(c.inclination == 0.0);
  CHECK(c.resolved["bed"]["inclination"].value_or(0.0) == bed.frame_inclination());
  // The frame's x axis points down the fall line (east here), y normal to the plane.
  const Eigen::Vector3d down = bed.to_world().col(0);
  CHECK(down.x() == Approx(std::cos(25.0 * M_PI / 180.0)));
  CHECK(down.y() == Approx(-std::sin(25.0 * M_PI / 180.0)));
  CHECK(down.z() == Approx(0.0).margin(1e-12));
  for (const Vec<3>& q : {Vec<3>(0.01, 0.03, 0.02), Vec<3>(-0.1, 0.2, -0.05), Vec<3>(0.15, -0.02, 0.1)}) {
    CHECK(bed.height<3>(q) == Approx(q.y()).margin(1e-6));  // (the GeoTIFF holds Float32)
    CHECK((bed.normal<3>(q) - Vec<3>(0, 1, 0)).norm() < 1e-5);
    CHECK((bed.nearest<3>(q) - Vec<3>(q.x(), 0.0, q.z())).norm() < 1e-6);
    CHECK(bed.local<3>(q).s == q.x());
  }
  // Gravity as on a straight bed at 25°.
  const Vec<3> g = bed.gravity<3>(9.81);
  CHECK(g.x() == Approx(9.81 * std::sin(25.0 * M_PI / 180.0)));
  CHECK(g.z() == 0.0);
  // The release: the lattice's columns whose foot maps into the 0.1 m × 0.1 m polygon (0.1 / cos 25°
  // along the slope), 4 deep (0.04 m at 0.01 m), each ρ Δx³ on a plane.
  Domain d{};
  const Particles<3> p = build_particles<3>(c, bed, d);
  CHECK(p.n_material % 4 == 0);
  double mass = 0;
  for (std::size_t a = 0; a < p.n_material; ++a) mass += p.mass[a];
  CHECK(p.mass[0] == Approx(1500.0 * 1e-6));
  CHECK(mass == Approx(1500.0 * 0.1 / std::cos(25.0 * M_PI / 180.0) * 0.1 * 0.04).epsilon(0.1));
}

TEST_CASE("dummy layers follow a curved DEM along its normal: no two closer than 0.4 dx, no gap over 0.85 dx",
          "[bed][surface][geometry]") {
  // A 25° plane with a bump and a hollow of 1.5 cm over 0.3 m (slopes to ±17° against the mean,
  // radii of curvature down to 0.15 m = 15 Δx), read as a raster of 5 mm cells.
  const double dx = 0.01;
  auto z = [](double e, double n) {
    return plane(e, 25.0) + 0.015 * std::cos(2 * M_PI * (e - 1000.0) / 0.3) * std::cos(2 * M_PI * (n - 2000.0) / 0.3);
  };
  const fs::path dem = write_dem("bumpy.tif", 120, 80, 0.005, 1000.0, 2000.4, z);
  const Case c = load_case_from_string(terrain_case(dem.string()), (dir() / "t.toml").string());
  const Bed& bed = *c.bed;
  Domain d{};
  const Particles<3> p = build_particles<3>(c, bed, d);
  std::vector<Vec<3>> dummies(p.x.begin() + static_cast<long>(p.n_material), p.x.end());
  // The dummies in buckets of Δx: every pair closer than Δx lies in neighbouring buckets.
  std::map<std::array<long, 3>, std::vector<Vec<3>>> buckets;
  auto bucket = [&](const Vec<3>& x) {
    return std::array<long, 3>{std::lround(std::floor(x.x() / dx)), std::lround(std::floor(x.y() / dx)),
                               std::lround(std::floor(x.z() / dx))};
  };
  for (const auto& x : dummies) buckets[bucket(x)].push_back(x);
  // The nearest dummy to q (∞ beyond Δx), x itself left out.
  auto nearest_to = [&](const Vec<3>& q, const Vec<3>* self) {
    const auto b = bucket(q);
    double best = std::numeric_limits<double>::infinity();
    for (long i = -1; i <= 1; ++i)
      for (long j = -1; j <= 1; ++j)
        for (long k = -1; k <= 1; ++k) {
          auto it = buckets.find({b[0] + i, b[1] + j, b[2] + k});
          if (it == buckets.end()) continue;
          for (const auto& y : it->second)
            if (!self || y != *self) best = std::min(best, (y - q).norm());
        }
    return best;
  };
  double min_apart = 1e9;
  for (const auto& x : dummies) min_apart = std::min(min_apart, nearest_to(x, &x));
  // Every point of each layer's sheet (at the layers' depths along the normal, sampled every Δx/4
  // away from the edges) has a dummy within the gap; and the band between the sheets.
  const Surface& s = *bed.surface();
  double sheet_gap = 0, band_gap = 0;
  const double x_lo = s.x0() + 3 * dx, x_hi = s.x0() + (s.nx() - 1) * s.spacing() - 3 * dx;
  const double z_lo = s.z0() + 3 * dx, z_hi = s.z0() + (s.nz() - 1) * s.spacing() - 3 * dx;
  for (double x = x_lo; x < x_hi; x += 0.25 * dx)
    for (double zz = z_lo; zz < z_hi; zz += 0.25 * dx) {
      const Eigen::Vector3d foot(x, s.surface_y(x, zz), zz), n = s.normal_at(x, zz);
      for (double depth = 0.5 * dx; depth < d.boundary_layers * dx; depth += 0.25 * dx) {
        const Vec<3> q = foot - depth * n;
        const double nearest = nearest_to(q, nullptr);
        band_gap = std::max(band_gap, nearest);
        if (std::abs(std::fmod(depth - 0.5 * dx, dx)) < 1e-9) sheet_gap = std::max(sheet_gap, nearest);
      }
    }
  INFO("dummies " << dummies.size() << ": closest pair " << min_apart / dx << " dx, widest gap in a layer "
                  << sheet_gap / dx << " dx, in the band between layers " << band_gap / dx << " dx");
  CHECK(min_apart >= 0.4 * dx);
  CHECK(sheet_gap <= 0.85 * dx);
  // Between the layers a cubic lattice's own hole is √3/2 = 0.87 Δx; the curved bed's within 0.95.
  CHECK(band_gap <= 0.95 * dx);
  // The dummies' normals are the surface's (the wall contact reads them).
  for (std::size_t b = p.n_material; b < p.size(); b += 97) {
    const Eigen::Vector3d f = s.foot(p.x[b]).normal;
    CHECK((p.wall_normal(b) - f).norm() < 0.05);
  }
}

TEST_CASE("DEM and release errors name the key, the cell and the fix", "[case][surface]") {
  const fs::path dem = write_dem("plane30.tif", 60, 40, 0.01, 1000.0, 2000.4, [](double e, double) { return plane(e, 30.0); });
  CHECK_THAT(error_of(terrain_case("/nonexistent/dem.tif")), Contains("[bed] surface_file") && Contains("no such file"));
  CHECK_THAT(error_of(terrain_case(dem.string(), "surface_window = [[999.0, 2000.0], [1000.3, 2000.3]]")),
             Contains("[bed] surface_window") && Contains("outside the raster") && Contains("move or shrink"));
  // No data under the release.
  const fs::path holey = write_dem("holey.tif", 60, 40, 0.01, 1000.0, 2000.4, [](double e, double n) {
    return std::abs(e - 1000.155) < 0.006 && std::abs(n - 2000.155) < 0.006 ? no_data : plane(e, 30.0);
  });
  CHECK_THAT(error_of(terrain_case(holey.string())), Contains("[release] polygon") && Contains("no data") &&
                                                         Contains("column 15, row 24") && Contains("gdal_fillnodata"));
  // A cliff the layers cannot follow.
  const fs::path cliff = write_dem("cliff.tif", 60, 40, 0.01, 1000.0, 2000.4, [](double e, double) {
    return plane(e, 20.0) - (e > 1000.45 ? 0.2 : 0.0);
  });
  CHECK_THAT(error_of(terrain_case(cliff.string())), Contains("[bed] surface_file") &&
                                                         Contains("cannot follow the ground") && Contains("cell (column") &&
                                                         Contains("bed.surface_window"));
  CHECK_THAT(error_of(terrain_case(dem.string(), "", "polygon = [[1000.1, 2000.1], [1000.2, 2000.1]]\ndepth = 0.04")),
             Contains("[release] polygon") && Contains("at least 3"));
  CHECK_THAT(error_of(terrain_case(dem.string(), "", "polygon = [[1000.1, 2000.1], [1000.2, 2000.1], [1001.2, 2000.2]]\ndepth = 0.04")),
             Contains("[release] polygon") && Contains("point 3") && Contains("outside the DEM"));
  CHECK_THAT(error_of(terrain_case(dem.string(), "", "polygon = [[1000.1, 2000.1], [1000.2, 2000.1], [1000.2, 2000.2]]")),
             Contains("[release] depth") && Contains("missing"));
  // A release without a DEM, a DEM in 2D.
  CHECK_THAT(error_of(R"(
[material]
density = 1500.0
youngs_modulus = 1.0e6
poisson_ratio = 0.3
friction_angle = 30.0
[column]
width = 0.1
height = 0.05
[bed]
length = 1.0
[release]
depth = 0.1
[numerics]
particle_spacing = 0.005
)"), Contains("[release] depth") && Contains("bed.surface_file"));
  std::string two_d = terrain_case(dem.string());
  two_d.replace(two_d.find("dimension = 3"), 13, "dimension = 2");
  CHECK_THAT(error_of(two_d), Contains("[bed] surface_file") && Contains("3D"));
}

TEST_CASE("a sliding surface: the release is the ground between the two rasters, the bed the lower", "[case][surface]") {
  // The ground a 30° plane; the sliding surface a bowl under the polygon [1000.1, 1000.6] ×
  // [2000.1, 2000.5], 3 cm deep (vertically) in its middle, meeting the ground at the polygon's edge.
  auto ground = [](double e, double) { return plane(e, 30.0); };
  auto bowl = [](double e, double n) {
    const double u = (e - 1000.1) / 0.5, v = (n - 2000.1) / 0.4;
    if (u < 0 || u > 1 || v < 0 || v > 1) return 0.0;
    return 0.03 * std::pow(std::sin(M_PI * u) * std::sin(M_PI * v), 2);
  };
  const fs::path dem = write_dem("ground.tif", 80, 60, 0.01, 1000.0, 2000.6, ground);
  const fs::path slide = write_dem("slide.tif", 80, 60, 0.01, 1000.0, 2000.6,
                                   [&](double e, double n) { return ground(e, n) - bowl(e, n); });
  const Case c = load_case_from_string(
      terrain_case(dem.string(), "", "polygon = [[1000.1, 2000.1], [1000.6, 2000.1], [1000.6, 2000.5], [1000.1, 2000.5]]\n"
                                     "surface_file = \"" + slide.string() + "\""),
      (dir() / "t.toml").string());
  // The thickness normal to the slope: 3 cm × cos 30° at the deepest cell.
  CHECK(c.release_thickness == Approx(0.03 * std::cos(M_PI / 6)).epsilon(0.01));
  const Bed& bed = *c.bed;
  Domain d{};
  const Particles<3> p = build_particles<3>(c, bed, d);
  // 2.6 cm in the middle: three particles deep at 1 cm.
  REQUIRE(p.n_material > 0);
  double top = -1e9;
  for (std::size_t a = 0; a < p.n_material; ++a) top = std::max(top, bed.height<3>(p.x[a]));
  CHECK(top == Approx(0.025).margin(2e-3));
  // The bed under the middle is the sliding surface: 3 cm below the ground there.
  const Eigen::Vector3d mid = bed.surface()->frame_of_world(Eigen::Vector3d(0.35, plane(1000.35, 30.0) - 0.03, 0.3));
  CHECK(bed.height<3>(Vec<3>(mid)) == Approx(0.0).margin(1e-3));
}
