// A low flat block on a Coulomb bed (cases/validation/block_slope_*.toml, φ = δ = 25°): below
// δ the block does not slide (its rear half stays put; only the free front edge slumps), above
// it the block keeps moving. Fast qualitative checks; the report (scripts/validate.sh) holds the
// acceleration to the rigid-block value.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "case/case.hpp"
#include "solver/solver.hpp"

using namespace gransph;

namespace {
Case block(int theta) {
  return load_case(std::string(GRANSPH_SOURCE_DIR) + "/cases/validation/block_slope_" + std::to_string(theta) + ".toml",
                   {{"case.end_time", "0.2"}});
}

void run_to(Solver& s, double end) {
  while (s.time() < end - 1e-15) s.step(std::min(s.stable_dt(), end - s.time()));
}

struct Moved {
  double rear_median, mean;
};
Moved moved(const Solver& s, double width) {
  const Particles& p = s.particles();
  std::vector<double> rear;
  double mean = 0;
  for (std::size_t a = 0; a < p.n_material; ++a) {
    const double d = p.x[a].x() - p.x0[a].x();  // bed frame: along the bed
    mean += d;
    if (p.x0[a].x() < 0.5 * width) rear.push_back(d);
  }
  std::nth_element(rear.begin(), rear.begin() + static_cast<long>(rear.size() / 2), rear.end());
  return {rear[rear.size() / 2], mean / static_cast<double>(p.n_material)};
}
}  // namespace

TEST_CASE("a block on a bed inclined below its friction angle does not slide", "[verification][block]") {
  const Case c = block(10);
  Solver s(c);
  run_to(s, 0.2);
  const Moved m = moved(s, c.width);
  INFO("rear-half median displacement " << m.rear_median << " m, centre of mass " << m.mean << " m");
  CHECK(std::abs(m.rear_median) < 0.5 * c.particle_spacing);
  // The free front face slumps like a small column: at most its wedge (≈ H/W of the block's mass)
  // spreads by about its height, so the centre of mass moves well under H/2; sliding would move
  // the rear half too.
  CHECK(std::abs(m.mean) < 0.5 * c.height);
}

TEST_CASE("a block on a bed inclined above its friction angle keeps moving", "[verification][block]") {
  const Case c = block(35);
  Solver s(c);
  run_to(s, 0.1);
  const double d1 = moved(s, c.width).mean;
  run_to(s, 0.2);
  const double d2 = moved(s, c.width).mean;
  // Rigid Coulomb block: d = a t²/2, a = g (sin θ − cos θ tan δ) = 1.88 m/s² → 9.4 mm, 37.6 mm.
  INFO("centre-of-mass displacement " << d1 << " m at 0.1 s, " << d2 << " m at 0.2 s");
  CHECK(d1 > 0.005);
  CHECK(d2 > 3.0 * d1);  // accelerating (t² gives 4×), not creeping to a stop
}
