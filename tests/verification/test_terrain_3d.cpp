// 3D terrain (issue 28, part 7): a DEM of an analytic inclined plane, read through GDAL, gives the
// straight bed's 3D result — the same release, the same material, the front within 3 % and the
// deposit's heights within 2 Δx rms.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <map>

#include <fmt/format.h>

#include "bed/raster.hpp"
#include "case/case.hpp"
#include "diagnostics/diagnostics.hpp"
#include "io/hazard_maps.hpp"
#include "solver/solver.hpp"

using namespace gransph;
namespace fs = std::filesystem;

namespace {
template <int Dim>
void run_to(Solver<Dim>& s, double end) {
  while (s.time() < end - 1e-15) s.step(std::min(s.stable_dt(), end - s.time()));
}

constexpr double theta = 15.0, dx = 0.01;
constexpr double W = 0.08, H = 0.05, D = 0.08;  // the release: along, normal to, across the slope

std::string material() {
  return R"(
[material]
density = 1500.0
youngs_modulus = 1.0e5
poisson_ratio = 0.3
friction_angle = 30.0
)";
}
std::string common(double end) {
  return fmt::format("[case]\ndimension = 3\nend_time = {}\noutput_interval = {}\nslip_surfaces = false\n", end, end) +
         material();
}

// The deposit: per Δx × Δx bin of (along from the release's rear, across from its middle), the top of
// the material above the bed.
std::map<std::pair<long, long>, double> deposit(const Solver<3>& s, double rear, double middle) {
  std::map<std::pair<long, long>, double> top;
  const auto& p = s.particles();
  for (std::size_t a = 0; a < p.n_material; ++a) {
    const BedPoint b = s.bed().local<3>(p.x[a]);
    const std::pair<long, long> key{std::lround(std::floor((b.s - rear) / dx)), std::lround(std::floor((p.x[a].z() - middle) / dx))};
    top[key] = std::max(top[key], b.n + 0.5 * dx);
  }
  return top;
}
}  // namespace

TEST_CASE("a DEM of an inclined plane gives the straight bed's 3D result", "[verification][3d][terrain][surface]") {
  // The plane falls east at θ = 15° (the bed's friction 30°: the collapse comes to rest) over 0.6 m × 0.3 m of 1 cm cells. Its frame (bed/surface.hpp)
  // has its origin on the plane over the window's middle (E_c, N_c), x down the fall line: a point
  // x' along it lies at E = E_c + x' cos θ, N = N_c − z'. The release's edges lie on the lattice's
  // cell boundaries there, as the column's do on the straight bed.
  const fs::path dir = fs::temp_directory_path() / "gransph_terrain_3d";
  fs::create_directories(dir);
  const double th = theta * M_PI / 180.0, e0 = 1000.0, n0 = 2000.3, ec = 1000.3, nc = 2000.15;
  Raster r;
  r.columns = 60, r.rows = 30;
  r.geotransform = {e0, 0.01, 0.0, n0, 0.0, -0.01};
  std::vector<double> z;
  for (int row = 0; row < r.rows; ++row)
    for (int col = 0; col < r.columns; ++col) z.push_back(-std::tan(th) * (r.centre_x(col) - e0));
  write_geotiff(dir / "plane.tif", r, z, "elevation");
  const double rear = -0.28;  // x' of the release's upslope edge
  const double e_a = ec + rear * std::cos(th), e_b = ec + (rear + W) * std::cos(th);
  const double n_a = nc - 0.5 * D, n_b = nc + 0.5 * D;
  const double end = 0.6;  // the front still from 0.5 s to 0.75 s (some particles creep at up to 4.5 cm/s)
  const std::string on_dem = common(end) + fmt::format(R"(
[bed]
surface_file = "{}"
condition = "friction"
friction_angle = 30.0
[release]
polygon = [[{:.12g}, {:.12g}], [{:.12g}, {:.12g}], [{:.12g}, {:.12g}], [{:.12g}, {:.12g}]]
depth = {}
[numerics]
particle_spacing = {}
)", (dir / "plane.tif").string(), e_a, n_a, e_b, n_a, e_b, n_b, e_a, n_b, H, dx);
  // The straight bed: the column at position P, no walls, the bed as wide as the DEM.
  const double P = 0.05;
  const std::string straight = common(end) + fmt::format(R"(
[column]
width = {}
height = {}
depth = {}
position = {}
[bed]
inclination = {}
length = 0.6
width = 0.3
back_wall = false
side_walls = false
condition = "friction"
friction_angle = 30.0
[numerics]
particle_spacing = {}
)", W, H, D, P, theta, dx);
  const Case c_dem = load_case_from_string(on_dem, (dir / "dem.toml").string());
  const Case c_line = load_case_from_string(straight, (dir / "straight.toml").string());
  Solver<3> s_dem(c_dem);
  Solver<3> s_line(c_line);
  HazardMaps maps(*s_dem.bed().surface(), dx, s_dem.particles(), c_dem.release_volume);
  maps.sample(s_dem.particles(), 0.0, -1e9, 1e9);
  REQUIRE(s_dem.particles().n_material == s_line.particles().n_material);  // 8 × 5 × 8
  run_to(s_dem, end);
  run_to(s_line, end);
  const double gap = s_dem.kernel().support();
  const double f_dem = front_position(s_dem.particles(), s_dem.bed(), dx, gap) - rear;
  const double f_line = front_position(s_line.particles(), s_line.bed(), dx, gap) - P;
  // Across: the DEM's middle is z' = 0, the straight bed's z = bed.width / 2.
  const auto d_dem = deposit(s_dem, rear, 0.0), d_line = deposit(s_line, P, 0.15);
  std::map<std::pair<long, long>, std::pair<double, double>> both;
  for (const auto& [k, v] : d_dem) both[k].first = v;
  for (const auto& [k, v] : d_line) both[k].second = v;
  double sum2 = 0;
  for (const auto& [k, v] : both) sum2 += std::pow(v.first - v.second, 2);
  const double rms = std::sqrt(sum2 / static_cast<double>(both.size()));
  auto mean_s = [](const Solver<3>& sv) {
    double m = 0;
    for (std::size_t a = 0; a < sv.particles().n_material; ++a) m += sv.bed().local<3>(sv.particles().x[a]).s;
    return m / static_cast<double>(sv.particles().n_material);
  };
  auto max_s = [](const Solver<3>& sv) {
    double m = -1e9;
    for (std::size_t a = 0; a < sv.particles().n_material; ++a) m = std::max(m, sv.bed().local<3>(sv.particles().x[a]).s);
    return m;
  };
  INFO("centroid from the release's rear: DEM " << mean_s(s_dem) - rear << " m, straight " << mean_s(s_line) - P
       << "; farthest: DEM " << max_s(s_dem) - rear << ", straight " << max_s(s_line) - P);
  INFO("front from the release's rear: DEM " << f_dem << " m, straight bed " << f_line << " m; deposit rms " << rms
                                             << " m over " << both.size() << " bins");
  CHECK(f_dem == Approx(f_line).epsilon(0.03));
  CHECK(rms < 2.0 * dx);
  CHECK(f_line > W + 2 * dx);  // it flowed

  // The hazard maps (io/hazard_maps.hpp): on the DEM's grid, georeferenced as it is; the deposit
  // integrates to the release's volume from the rasters (W × D × H here) within 2 %.
  const double gap_dem = s_dem.kernel().support();
  const BulkExtent bulk = bulk_of(bulk_runs(s_dem.particles(), s_dem.bed(), gap_dem), gap_dem);
  const HazardMaps::Travel travel = maps.sample(s_dem.particles(), end, bulk.begin, bulk.end);
  const auto figures = maps.write(dir / "maps");
  INFO("release " << figures.at("release_volume_m3") << " m³, deposit " << figures.at("deposit_volume_m3")
                  << " m³; travel angle " << travel.angle << " deg over " << travel.horizontal << " m");
  CHECK(figures.at("release_volume_m3") == Approx(W * D * H).epsilon(1e-3));
  CHECK(figures.at("deposit_to_release_volume") == Approx(1.0).epsilon(0.02));
  // From the crown to the farthest point: steeper than the plane (the crown stands above it), less
  // steep than the bed's 30° friction.
  CHECK(travel.angle > theta);
  CHECK(travel.angle < 30.0);
  const Raster deposit = read_raster(dir / "maps" / "deposit_depth.tif");
  CHECK(deposit.columns == r.columns);
  CHECK(deposit.geotransform == r.geotransform);
  double integral = 0;
  for (double v : deposit.z) integral += std::isnan(v) ? 0.0 : v * 1e-4;
  CHECK(integral == Approx(figures.at("deposit_volume_m3")).epsilon(1e-5));  // (Float32)
  const Raster arrival = read_raster(dir / "maps" / "arrival_time.tif");
  double latest = 0;
  for (double v : arrival.z) latest = std::isnan(v) ? latest : std::max(latest, v);
  CHECK(latest == Approx(end));  // sampled twice here: at 0 and at the end
}

namespace {
// The shipped hillslope (cases/terrain/hillslope_profile.csv): world (x, y), 35°, 25°, 15°, 6°, level.
constexpr double hill_x[] = {0.0, 0.4, 0.8, 1.2, 1.6, 2.6}, hill_y[] = {0.800, 0.520, 0.333, 0.226, 0.184, 0.184};
double hillslope(double x) {  // (beyond its top: on up its first segment)
  if (x < 0.0) return hill_y[0] + (hill_y[0] - hill_y[1]) * (-x) / hill_x[1];
  for (int k = 0; k + 1 < 6; ++k)
    if (x <= hill_x[k + 1]) return hill_y[k] + (hill_y[k + 1] - hill_y[k]) * (x - hill_x[k]) / (hill_x[k + 1] - hill_x[k]);
  return hill_y[5];
}
}  // namespace

// The strip spreads across from its side faces at ~1 m/s, which thins its middle: 0.2 m wide on a
// DEM 2 m across its front fell 8.5 % short of the profile's (advance 1.291 m against 1.411 m by 1.6 s;
// 2 400 material particles), and 0.8 m across was too narrow (particles left the DEM's side by
// 0.54 s). 0.4 m wide on 2.4 m: 1.379 m against 1.411 m (−2.3 %; 4 800 and 120 material particles),
// ≈ 20 s on 2 threads.
TEST_CASE("a DEM of the 2D hillslope extruded across gives the 2D terrain result", "[extruded][3d][terrain][surface]") {
  // cases/terrain/hillslope_landslide.toml at Δx = 1 cm (15 × 8 particles; E = 0.1 MPa for the step:
  // the 2D front stops by 1.5 s, 1.53 m along the bed; run to 1.6 s), without its back wall, which a DEM cannot
  // have; the same release on a DEM of the profile, extruded 2.4 m across (map E = the profile's x,
  // its elevation y; its first segment carried 0.3 m on up, so that the surface resampled in the mean
  // plane's frame covers the release's rear), 0.4 m wide: its middle flows as the plane-strain mass
  // does, its sides spread.
  // The front's advance in the world's x (horizontal, down the profile) from its place at t = 0.
  const fs::path dir = fs::temp_directory_path() / "gransph_terrain_extruded";
  fs::create_directories(dir);
  const double c = 0.01, across = 2.4, wide = 0.4, P = 0.05, L = 0.15, H = 0.08, end = 1.6;
  Raster r;
  r.columns = 250, r.rows = static_cast<int>(std::lround(across / c));
  r.geotransform = {-0.3, c, 0.0, across, 0.0, -c};
  std::vector<double> z;
  for (int row = 0; row < r.rows; ++row)
    for (int col = 0; col < r.columns; ++col) z.push_back(hillslope(r.centre_x(col)));
  write_geotiff(dir / "hillslope.tif", r, z, "elevation");
  const std::string material = R"(
[material]
density = 1500.0
youngs_modulus = 1.0e5
poisson_ratio = 0.3
friction_angle = 30.0
)";
  const std::string head = fmt::format("[case]\nend_time = {}\noutput_interval = {}\nslip_surfaces = false\n", end, end);
  // The 2D column's footprint on the 35° segment: from P to P + L along it.
  const double th = std::atan((hill_y[0] - hill_y[1]) / hill_x[1]);
  const double e_a = P * std::cos(th), e_b = (P + L) * std::cos(th), n_a = 0.5 * (across - wide), n_b = n_a + wide;
  const std::string on_dem = head + "dimension = 3\n" + material + fmt::format(R"(
[bed]
surface_file = "{}"
surface_resample = {}
condition = "friction"
friction_angle = 25.0
[release]
polygon = [[{:.12g}, {:.12g}], [{:.12g}, {:.12g}], [{:.12g}, {:.12g}], [{:.12g}, {:.12g}]]
depth = {}
[numerics]
particle_spacing = {}
)", (dir / "hillslope.tif").string(), c, e_a, n_a, e_b, n_a, e_b, n_b, e_a, n_b, H, c);
  const std::string profile = head + material + fmt::format(R"(
[column]
width = {}
height = {}
position = {}
[bed]
profile_file = "{}"
back_wall = false
condition = "friction"
friction_angle = 25.0
[numerics]
particle_spacing = {}
)", L, H, P, std::string(GRANSPH_SOURCE_DIR) + "/cases/terrain/hillslope_profile.csv", c);
  Solver<3> s3(load_case_from_string(on_dem, (dir / "dem.toml").string()));
  Solver<2> s2(load_case_from_string(profile, (dir / "profile.toml").string()));
  const double gap3 = s3.kernel().support(), gap2 = s2.kernel().support();
  const Surface& surface = *s3.bed().surface();
  // The front's world x: in 2D the bed's point at the front's arc length; on the DEM the surface's
  // point at the front's x (down the mean plane's fall line, which is east: the DEM varies with E
  // only) on the release's middle line.
  double middle = 0;
  for (std::size_t a = 0; a < s3.particles().n_material; ++a) middle += s3.particles().x[a].z();
  middle /= static_cast<double>(s3.particles().n_material);
  auto front3 = [&] {
    const double f = front_position(s3.particles(), s3.bed(), c, gap3);
    return surface.world_of(Eigen::Vector3d(f, surface.surface_y(f, middle), middle)).x();
  };
  auto front2 = [&] {
    const Eigen::Vector2d q = s2.bed().place(front_position(s2.particles(), s2.bed(), c, gap2), 0.0);
    return (s2.bed().world_origin() + s2.bed().to_world() * Eigen::Vector3d(q.x(), q.y(), 0.0)).x();
  };
  const double start3 = front3(), start2 = front2();
  run_to(s2, end);
  run_to(s3, end);
  const double advance3 = front3() - start3, advance2 = front2() - start2;
  INFO("front at t = 0: DEM E = " << start3 + r.geotransform[0] << " m, profile x = " << start2 << " m; advance in x by " << end
       << " s: DEM " << advance3 << " m, profile " << advance2 << " m (" << s3.particles().n_material << " and "
       << s2.particles().n_material << " material particles)");
  CHECK(advance2 > 1.0);                       // onto the 6° segment (x > 1.2 m from the top)
  CHECK(advance3 == Approx(advance2).epsilon(0.05));
}
