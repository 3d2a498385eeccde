// A column at rest in a box, and the run-level guarantees: geostatic stress, no particle through
// the bed, mass conserved, results independent of the thread count.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <omp.h>
#include <unistd.h>

#include "case/case.hpp"
#include "solver/run.hpp"
#include "solver/solver.hpp"

using namespace gransph;
namespace fs = std::filesystem;

namespace {
const char* box = R"(
[case]
name = "box"
end_time = 0.15
output_interval = 0.05
[material]
density = 2000.0
youngs_modulus = 1.0e6
poisson_ratio = 0.3
friction_angle = 30.0
[column]
width = 0.06
height = 0.06
[bed]
length = 0.06
front_wall = true
[numerics]
particle_spacing = 0.002
)";

const char* collapse = R"(
[case]
name = "small_collapse"
end_time = 0.06
output_interval = 0.02
[material]
density = 2650.0
youngs_modulus = 0.84e6
poisson_ratio = 0.3
friction_angle = 19.8
[column]
width = 0.04
height = 0.04
[bed]
inclination = 15.0
length = 0.2
[numerics]
particle_spacing = 0.002
)";

void run_to(Solver<2>& s, double end) {
  while (s.time() < end - 1e-15) s.step(std::min(s.stable_dt(), end - s.time()));
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}
}  // namespace

// With each pressure: the rate form (I&G 3), and the density state (docs/method.md §6.1: the carried
// density starts at ρ_c(1 + p₀/K) and stays there at rest, so σ_yy does), for both models.
TEST_CASE("a column at rest in a box keeps the geostatic state and stays above the bed",
          "[verification][geostatic]") {
  const Overrides variants[] = {{},
                                {{"material.pressure", "\"state\""}},
                                {{"material.model", "\"mu_i\""}},
                                {{"material.model", "\"mu_i\""}, {"numerics.av_reconstruction", "\"linear\""}}};
  for (const Overrides& ov : variants) {
    const Case c = load_case_from_string(box, "box.toml", ov);
    INFO("model " << c.material_model << ", pressure " << c.pressure << ", av_reconstruction " << c.av_reconstruction);
    Solver<2> s(c);
    run_to(s, 0.15);  // ≈ 60 P-wave transits of the column
    const Particles<2>& p = s.particles();
    const double H = c.height, rho_g = c.density * c.gravity;
    int checked = 0;
    double worst = 0.0;
    for (std::size_t a = 0; a < p.n_material; ++a) {
      REQUIRE(p.x[a].y() > 0.0);                 // nothing entered the bed
      REQUIRE(p.x[a].x() > 0.0);                 // nor the walls
      REQUIRE(p.x[a].x() < c.width);
      const double depth = H - p.x0[a].y();
      if (depth < 0.2 * H || depth > 0.8 * H) continue;  // away from the free surface and the bed
      const double expected = -rho_g * depth;
      worst = std::max(worst, std::abs(p.sigma[a](1, 1) / expected - 1.0));
      ++checked;
    }
    INFO("worst relative error of σ_yy against ρ g depth: " << worst);
    CHECK(checked > 100);
    CHECK(worst < 0.05);
    // Settled: the column is still (elastic settlement only).
    double vmax = 0.0;
    for (std::size_t a = 0; a < p.n_material; ++a) vmax = std::max(vmax, p.u[a].norm());
    CHECK(vmax < 0.01);
  }
}

TEST_CASE("no particle is lost and the flowing column keeps its volume (ψ = 0)", "[verification][conservation]") {
  // Particle masses never change, so Σ m is not a test; the volume is: with ψ = 0 plastic flow is
  // isochoric and the elastic volume change is below ρgH/K = 0.15 %, so Σ m_a/ρ_a of the material
  // must stay within 1 % of the column's w × H (summation density: 1 % is the density scatter of
  // a disordered particle arrangement). A density that drifts, clumps or dilates fails it.
  const Case c = load_case_from_string(collapse, "collapse.toml");
  Solver<2> s(c);
  const std::size_t n0 = s.particles().n_material;
  const std::vector<std::int64_t> ids0(s.particles().id.begin(), s.particles().id.begin() + static_cast<long>(n0));
  const double V0 = c.width * c.height;
  for (double t : {0.02, 0.04, 0.06}) {
    run_to(s, t);
    const Particles<2>& p = s.particles();
    REQUIRE(p.n_material == n0);
    double V = 0.0, moved = 0.0;
    for (std::size_t a = 0; a < p.n_material; ++a) {
      V += p.mass[a] / p.rho[a];
      moved = std::max(moved, (p.x[a] - p.x0[a]).norm());
    }
    INFO("t = " << t << " s: volume " << V << " m² against " << V0 << " m²; largest displacement " << moved << " m");
    CHECK(V == Approx(V0).epsilon(0.01));
    if (t > 0.05) CHECK(moved > 2.0 * c.particle_spacing);  // by then it does flow
  }
  std::vector<std::int64_t> ids(s.particles().id.begin(), s.particles().id.begin() + static_cast<long>(n0));
  std::sort(ids.begin(), ids.end());
  std::vector<std::int64_t> sorted0 = ids0;
  std::sort(sorted0.begin(), sorted0.end());
  CHECK(ids == sorted0);  // the same material particles, reordered
}

TEST_CASE("frames are identical with 1 and 2 threads", "[verification][threads]") {
  const Case c = load_case_from_string(collapse, "collapse.toml");
  const fs::path base = fs::temp_directory_path() / ("gransph_threads_" + std::to_string(::getpid()));
  RunOptions one, two;
  one.out_dir = base / "one", two.out_dir = base / "two";
  one.overwrite = two.overwrite = true;
  omp_set_num_threads(1);
  const RunResult r1 = run_case(c, one);
  omp_set_num_threads(2);
  const RunResult r2 = run_case(c, two);
  REQUIRE(r1.frames == 4);
  REQUIRE(r2.frames == r1.frames);
  CHECK(r1.steps == r2.steps);
  for (int k = 0; k < r1.frames; ++k) {
    const std::string f = "frames/small_collapse_" + std::string(6 - std::to_string(k).size(), '0') + std::to_string(k) + ".vtu";
    INFO(f);
    const std::string a = slurp(one.out_dir / f), b = slurp(two.out_dir / f);
    REQUIRE(!a.empty());
    CHECK(a == b);
  }
  CHECK(slurp(one.out_dir / "diagnostics.csv") == slurp(two.out_dir / "diagnostics.csv"));
  CHECK(slurp(one.out_dir / "deposit_profile.csv") == slurp(two.out_dir / "deposit_profile.csv"));
  fs::remove_all(base);
  omp_set_num_threads(omp_get_num_procs());
}
