// The cell-linked neighbour list equals a brute-force search.
#include <catch2/catch.hpp>

#include <algorithm>
#include <random>
#include <set>

#include "sph/neighbours.hpp"

using namespace gransph;

TEST_CASE("neighbour lists equal brute force on random particle sets", "[neighbours]") {
  std::mt19937 rng(12345);
  for (int trial = 0; trial < 20; ++trial) {
    const double h = 0.01 * (1.0 + 0.1 * trial);
    Kernel kernel(KernelType::cubic_spline, h, 2);
    std::uniform_real_distribution<double> ux(-0.1, 0.3), uy(-0.05, 0.12);
    const std::size_t n = 200 + 37 * trial, n_material = n * 2 / 3;
    std::vector<Vec<2>> x(n);
    for (auto& p : x) p = Vec<2>(ux(rng), uy(rng));
    if (trial % 5 == 0) x[3] = x[4];  // coincident particles
    NeighbourList<2> list;
    list.build(x, n_material, kernel);
    const double r2 = kernel.support() * kernel.support();
    std::size_t total = 0;
    for (std::size_t i = 0; i < n; ++i) {
      std::set<std::uint32_t> expected, found;
      for (std::size_t j = 0; j < n; ++j) {
        if (j == i || (i >= n_material && j >= n_material)) continue;
        if ((x[i] - x[j]).squaredNorm() < r2) expected.insert(static_cast<std::uint32_t>(j));
      }
      for (auto q = list.begin(i); q < list.end(i); ++q) {
        const auto j = list.j(q);
        CHECK(found.insert(j).second);  // no duplicates
        CHECK(list.F(q) == kernel.gradient_factor((x[i] - x[j]).norm()));
      }
      REQUIRE(found == expected);
      total += found.size();
    }
    CHECK(list.pairs() == total);
  }
}

TEST_CASE("a non-finite position is reported, not searched", "[neighbours]") {
  Kernel kernel(KernelType::cubic_spline, 0.01, 2);
  std::vector<Vec<2>> x = {Vec<2>(0, 0), Vec<2>(std::nan(""), 0)};
  NeighbourList<2> list;
  CHECK_THROWS_WITH(list.build(x, 2, kernel), Catch::Contains("not finite"));
}
