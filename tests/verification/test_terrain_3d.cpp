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
