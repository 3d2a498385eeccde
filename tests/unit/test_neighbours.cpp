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

// Brute force in 2D or 3D: the sorted in-support neighbours of i.
template <int Dim>
std::vector<std::uint32_t> brute(const std::vector<Vec<Dim>>& x, std::size_t n_material, std::size_t i, double r2) {
  std::vector<std::uint32_t> out;
  for (std::size_t j = 0; j < x.size(); ++j) {
    if (j == i || (i >= n_material && j >= n_material)) continue;
    if ((x[i] - x[j]).squaredNorm() < r2) out.push_back(static_cast<std::uint32_t>(j));
  }
  return out;
}

template <int Dim>
void check_verlet_updates(std::uint32_t seed) {
  // Particles drift a little every step; the list with a skin rebuilds its candidates only now
  // and then, yet each update must give exactly the in-support list a fresh search gives (same
  // neighbours, ascending, with F for material and W for boundary particles; the boundary
  // neighbours from wall_begin on; the kernel sum Σ m_b W_ab of the summation density).
  std::mt19937 rng(seed);
  const double dx = 0.01, h = 1.2 * dx;
  const Kernel kernel(KernelType::cubic_spline, h, Dim);
  std::uniform_real_distribution<double> u(0.0, 1.0), jitter(-1.0, 1.0);
  const std::size_t n = Dim == 2 ? 600 : 1500, n_material = n * 3 / 4;
  std::vector<Vec<Dim>> x(n);
  for (auto& p : x)
    for (int k = 0; k < Dim; ++k) p[k] = u(rng) * (Dim == 2 ? 0.25 : 0.1);
  std::vector<double> mass(n);
  for (auto& m : mass) m = 1.0 + u(rng);
  NeighbourList<Dim> list;
  list.set_skin(0.1 * kernel.support());
  list.build(x, n_material, kernel);
  const double r2 = kernel.support() * kernel.support();
  long rebuilds = 0;
  for (int step = 0; step < 60; ++step) {
    for (std::size_t i = 0; i < n_material; ++i)  // only the material moves, as in a run
      for (int k = 0; k < Dim; ++k) x[i][k] += 0.004 * kernel.support() * jitter(rng);
    rebuilds += list.update(x, n_material, kernel, false, &mass) ? 1 : 0;
    for (std::size_t i = 0; i < n; ++i) {
      const auto expected = brute<Dim>(x, n_material, i, r2);
      std::vector<std::uint32_t> found;
      double mass_sum = mass[i] * kernel.W(0.0);
      for (auto q = list.begin(i); q < list.end(i); ++q) {
        const auto j = list.j(q);
        found.push_back(j);
        const double r = (x[i] - x[j]).norm();
        if (i < n_material) REQUIRE(list.F(q) == kernel.gradient_factor(r));
        else REQUIRE(list.W(q) == kernel.W(r));
        REQUIRE((q < list.wall_begin(i)) == (j < n_material));
        mass_sum += mass[j] * kernel.W(r);
      }
      INFO("step " << step << ", particle " << i);
      REQUIRE(found == expected);
      if (i < n_material) REQUIRE(list.mass_sum(i) == mass_sum);
    }
  }
  // 60 steps of up to 0.4 % of the support each: the skin (10 %) is used up after ~12 steps of a
  // particle moving straight, later for a random walk; so some rebuilds, far fewer than steps.
  CHECK(rebuilds >= 1);
  CHECK(rebuilds < 30);
}

TEST_CASE("Verlet updates with a skin give the fresh in-support list, in 2D and 3D", "[neighbours]") {
  check_verlet_updates<2>(7);
  check_verlet_updates<3>(11);
}

// A static boundary (a bed): the list keeps the boundary's cells and lists only the boundary rows
// with material near. Each update must still give the brute-force list, every row with neighbours
// must be among boundary_rows(), and a row that lost its candidates is listed (empty) once before
// it is dropped. The material moves far past the box of the first build (the grid it is clamped
// into), and is reordered now and then (a forced build that keeps the boundary).
template <int Dim>
void check_static_boundary(std::uint32_t seed) {
  std::mt19937 rng(seed);
  const double dx = 0.01, h = 1.2 * dx;
  const Kernel kernel(KernelType::cubic_spline, h, Dim);
  std::uniform_real_distribution<double> u(0.0, 1.0), jitter(-1.0, 1.0);
  const std::size_t n_material = Dim == 2 ? 150 : 300, n = n_material + (Dim == 2 ? 600 : 1500);
  std::vector<Vec<Dim>> x(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < Dim; ++k) x[i][k] = u(rng) * (k == 0 ? 0.6 : 0.06);
    if (i < n_material) x[i][0] *= 0.1;                 // the material in a blob at the bed's start
    else x[i][1] = -0.02 * u(rng);                      // the bed: a layer under y = 0
  }
  NeighbourList<Dim> list;
  list.set_skin(0.1 * kernel.support());
  list.set_static_boundary(true);
  list.build(x, n_material, kernel);
  REQUIRE(list.boundary_rows().size() == n - n_material);  // a first build lists every row
  const double r2 = kernel.support() * kernel.support();
  std::vector<std::uint8_t> had_neighbours(n, 0);  // at the last update
  std::size_t fewest = n;
  for (int step = 0; step < 120; ++step) {
    for (std::size_t i = 0; i < n_material; ++i) {  // downslope, and up past the box's top
      x[i][0] += 0.12 * kernel.support() * (1.0 + 0.5 * jitter(rng));
      x[i][1] += 0.02 * kernel.support() * (0.5 + jitter(rng));
    }
    bool forced = step % 25 == 24;
    if (forced) {  // the material reordered (as the solver's periodic sort): a forced build
      std::vector<Vec<Dim>> m(x.begin(), x.begin() + n_material);
      std::shuffle(m.begin(), m.end(), rng);
      std::copy(m.begin(), m.end(), x.begin());
    }
    list.update(x, n_material, kernel, forced);
    const auto& rows = list.boundary_rows();
    REQUIRE(std::is_sorted(rows.begin(), rows.end()));
    fewest = std::min(fewest, rows.size());
    std::vector<std::uint8_t> listed(n, 0);
    for (auto b : rows) listed[b] = 1;
    for (std::size_t i = 0; i < n; ++i) {
      const auto expected = brute<Dim>(x, n_material, i, r2);
      std::vector<std::uint32_t> found;
      for (auto q = list.begin(i); q < list.end(i); ++q) found.push_back(list.j(q));
      INFO("step " << step << ", particle " << i);
      REQUIRE(found == expected);
      // Listed: a row with neighbours, and one that had some (its sums see it empty once).
      if (i >= n_material && (!expected.empty() || had_neighbours[i])) REQUIRE(listed[i]);
      had_neighbours[i] = !expected.empty();
    }
  }
  // The material left most of the bed behind: far fewer rows listed than the bed has.
  CHECK(fewest < (n - n_material) / 2);
}

TEST_CASE("a static boundary lists only the rows near the material, and equals brute force", "[neighbours]") {
  check_static_boundary<2>(5);
  check_static_boundary<3>(13);
}
