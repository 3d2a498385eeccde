// The slabs' time-weighted balance (parallel/slabs.hpp, balance_of): the shares that equalise the
// ranks' busy times, and when the counts decide instead.
#include <catch2/catch.hpp>

#include <numeric>
#include <vector>

#include "parallel/slabs.hpp"

using namespace gransph;

TEST_CASE("a slower rank gets a smaller slab, in proportion to its rate", "[slabs]") {
  // Equal counts, rank 0 busy 9 s and rank 1 6 s: rates 40000/9 and 40000/6 per second, so the
  // shares 0.4 and 0.6 give both ranks the same time, 0.4 · 80000 / (40000/9) = 7.2 s.
  const SlabBalance b = balance_of({40000, 40000}, {9.0, 6.0});
  REQUIRE(b.share.size() == 2);
  CHECK(b.share[0] == Approx(0.4).epsilon(1e-12));
  CHECK(b.share[1] == Approx(0.6).epsilon(1e-12));
  CHECK(b.imbalance == Approx(9.0 / 7.5).epsilon(1e-12));  // largest busy time over the mean
  const double t0 = b.share[0] * 80000 / (40000 / 9.0), t1 = b.share[1] * 80000 / (40000 / 6.0);
  CHECK(t0 == Approx(t1).epsilon(1e-12));
}

TEST_CASE("equal rates keep the counts' proportions; shares sum to one", "[slabs]") {
  // Three ranks at the same rate (1000 particles per second) with unequal counts: balanced by
  // time only once each holds a third.
  const SlabBalance b = balance_of({3000, 1000, 2000}, {3.0, 1.0, 2.0});
  for (double s : b.share) CHECK(s == Approx(1.0 / 3.0).epsilon(1e-12));
  CHECK(std::accumulate(b.share.begin(), b.share.end(), 0.0) == Approx(1.0).epsilon(1e-12));
  CHECK(b.imbalance == Approx(1.5).epsilon(1e-12));
}

TEST_CASE("an unmeasured rank: equal shares and the imbalance of the counts", "[slabs]") {
  const SlabBalance b = balance_of({5000, 3000}, {0.0, 2.0});
  CHECK(b.share[0] == Approx(0.5));
  CHECK(b.share[1] == Approx(0.5));
  CHECK(b.imbalance == Approx(1.25).epsilon(1e-12));
  const SlabBalance empty = balance_of({0, 8000}, {1.0, 2.0});  // a rank with no material
  CHECK(empty.share[0] == Approx(0.5));
  CHECK(empty.imbalance == Approx(2.0).epsilon(1e-12));
}
