// Terrain: the physics does not depend on which way the bed's computational frame is turned. A
// collapse on the level run-out of a profile whose first segment falls at 30° (so the solver's
// frame is turned 30° from that run-out) matches the same collapse on a level straight bed.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include "case/case.hpp"
#include "diagnostics/diagnostics.hpp"
#include "solver/solver.hpp"

using namespace gransph;

namespace {
std::string collapse(const std::string& bed, double position) {
  return R"(
[case]
end_time = 0.4
[material]
density = 1500.0
youngs_modulus = 1.0e6
poisson_ratio = 0.3
friction_angle = 30.0
[column]
width = 0.1
height = 0.05
position = )" + std::to_string(position) + R"(
[bed]
)" + bed + R"(
[numerics]
particle_spacing = 0.005
)";
}

struct Spread {
  double runout, height;  // the bulk front's advance along the bed; the largest height above it
};

Spread run(const Case& c, double t_end) {
  Solver<2> s(c);
  const double dx = c.particle_spacing, gap = s.kernel().support();
  const double front0 = front_position(s.particles(), s.bed(), dx, gap);
  while (s.time() < t_end - 1e-15) s.step(std::min(s.stable_dt(), t_end - s.time()));
  const FrameDiagnostics d = measure(s.particles(), s.bed(), s.time(), dx, gap, front0, StressFreeTest{});
  return {d.runout, d.max_height};
}
}  // namespace

TEST_CASE("a collapse on a level run-out is the same whichever way the solver's frame is turned", "[terrain]") {
  // Level straight bed, no back wall: the column spreads both ways.
  const Case level = load_case_from_string(collapse("length = 1.0\nback_wall = false", 0.45), "cases/level.toml");
  // The same column on the level second segment of a profile falling at 30° first (the solver
  // works in that first segment's frame), 0.45 m past the kink.
  const double kink = 0.5 / std::cos(30.0 * M_PI / 180.0);
  const Case turned = load_case_from_string(
      collapse("profile = [[0.0, 0.288675134594813], [0.5, 0.0], [1.5, 0.0]]", kink + 0.45), "cases/turned.toml");
  REQUIRE(turned.bed->frame_inclination() == Approx(30.0));
  const Spread a = run(level, 0.4), b = run(turned, 0.4);
  INFO("level: runout " << a.runout << " height " << a.height);
  INFO("turned: runout " << b.runout << " height " << b.height);
  // The column has spread (the check is not of a column at rest) ...
  REQUIRE(a.runout > 5 * level.particle_spacing);
  // ... and the two agree: the lattice and the equations are the same, the order of the neighbour
  // sums (the cell grid turned by 30°) is not, so the runs part by round-off grown through the
  // flow. That growth, measured by perturbing E by 1e-9, 1e-8 and 1e-7 on the level bed (with the
  // pair formulas of solver/pair_terms.hpp), moves the bulk front (a particle's position, 11 Δx from
  // the start) by −0.39, +1.10 and +0.27 Δx: a spread of σ ≈ 0.6 Δx, so the difference of two runs
  // is held to 3σ√2 ≈ 2.5 Δx (measured: the turned run 2.2 Δx from the level one). The height moves by
  // 0.002 Δx: its band is 0.5 Δx (the turned run: 0.002 Δx).
  const double dx = level.particle_spacing;
  CHECK(std::abs(a.runout - b.runout) < 2.5 * dx);
  CHECK(std::abs(a.height - b.height) < 0.5 * dx);
}
