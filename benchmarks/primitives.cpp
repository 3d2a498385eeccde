// gransph_bench --primitives: what the pair loops are made of, timed on this machine. The measured
// half of the roofline where `perf stat` has no counters (a VM without a PMU): the cost per element
// of a gather over the neighbour list, of a square root (scalar and two-wide), of a division, and
// of the neighbour refresh itself (NeighbourList::update, no rebuild), on a 20 000-particle 2D
// lattice at the solver's h = 1.2 Δx and skin. Each figure is the best of `trials` (the fastest run
// is the one least disturbed by other work on the machine). See benchmarks/README.md, "Roofline".
#include "primitives.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include <Eigen/Core>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <omp.h>

#include "solver/solver.hpp"
#include "sph/neighbours.hpp"

namespace gransph {

namespace {
// The best time of `trials` runs of f, over `per` elements: ns per element.
template <class F>
double best_ns(int trials, double per, F&& f) {
  double best = 1e300;
  for (int t = 0; t < trials; ++t) {
    const double start = omp_get_wtime();
    f();
    best = std::min(best, omp_get_wtime() - start);
  }
  return best / per * 1e9;
}
}  // namespace

int run_primitives(const std::string& out, int threads) {
  if (threads < 1) throw std::runtime_error(fmt::format("--threads {}: a count of at least 1 is needed", threads));
  omp_set_num_threads(threads);
  const int nx = 200, ny = 100, trials = 5, reps = 50;
  const double dx = 0.001;
  // A square lattice, jittered by ±1 % Δx (a fixed seed): the rows' lengths of a settled column.
  std::vector<Vec<2>> x;
  std::mt19937 random(1);
  std::uniform_real_distribution<double> jitter(-0.01 * dx, 0.01 * dx);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) x.emplace_back((i + 0.5) * dx + jitter(random), (j + 0.5) * dx + jitter(random));
  const std::size_t n = x.size();
  const std::vector<double> mass(n, 2040.0 * dx * dx);
  const Kernel kernel(KernelType::cubic_spline, 1.2 * dx, 2);
  NeighbourList<2> list;
  list.set_skin(Solver<2>::neighbour_skin_ratio * kernel.support());
  list.update(x, n, kernel, true, &mass);
  const double pairs = static_cast<double>(list.pairs()) * reps;

  double sink = 0.0;  // every loop's result goes here, so that none is optimised away
  // Over the in-support list, as the pair loops run it (one row after another, its pairs in order).
  auto over_list = [&](auto&& term) {
    return [&, term] {
      for (int r = 0; r < reps; ++r) {
        double sum = 0.0;
#pragma omp parallel for reduction(+ : sum) schedule(static)
        for (std::size_t i = 0; i < n; ++i) {
          const Vec<2> xi = x[i];
          for (auto q = list.begin(i); q < list.end(i); ++q) sum += term(xi, x[list.j(q)], list.F(q));
        }
        sink += sum;
      }
    };
  };
  const double gather = best_ns(trials, pairs, over_list([](const Vec<2>& a, const Vec<2>& b, double F) {
    return F * (a - b).x();
  }));
  const double gather_sqrt = best_ns(trials, pairs, over_list([](const Vec<2>& a, const Vec<2>& b, double) {
    return std::sqrt((a - b).squaredNorm());
  }));
  const double refresh = best_ns(trials, pairs, [&] {
    for (int r = 0; r < reps; ++r) list.update(x, n, kernel, false, &mass);
    sink += list.mass_sum(n / 2);
  });
  // Streams of independent operations: four elements an iteration into two accumulators, so that
  // the adds' latency (one chain per accumulator) stays below what is timed.
  const std::size_t m = 1 << 18;
  std::vector<double> v(m);
  for (std::size_t i = 0; i < m; ++i) v[i] = 1.0 + 1e-6 * static_cast<double>(i);
  auto stream = [&](auto&& op) {
    return [&, op] {
      for (int r = 0; r < reps; ++r) {
        double sum = 0.0;
#pragma omp parallel reduction(+ : sum)
        {
          Eigen::Array2d a = Eigen::Array2d::Zero(), b = Eigen::Array2d::Zero();
#pragma omp for schedule(static)
          for (std::size_t i = 0; i < m; i += 4) {
            a += op(Eigen::Array2d(v[i], v[i + 1]));
            b += op(Eigen::Array2d(v[i + 2], v[i + 3]));
          }
          sum += (a + b).sum();
        }
        sink += sum;
      }
    };
  };
  const double per = static_cast<double>(m) * reps;
  const double sqrt_scalar = best_ns(trials, per, stream([](const Eigen::Array2d& a) {
    return Eigen::Array2d(std::sqrt(a[0]), std::sqrt(a[1]));
  }));
  const double sqrt_packed = best_ns(trials, per, stream([](const Eigen::Array2d& a) { return a.sqrt(); }));
  const double division = best_ns(trials, per, stream([](const Eigen::Array2d& a) { return 1.0 / a; }));
  const double multiply_add = best_ns(trials, per, stream([](const Eigen::Array2d& a) { return 1.0000001 * a + 0.5; }));

  const double per_row = static_cast<double>(list.pairs()) / static_cast<double>(n);
  std::printf("primitives on %d thread(s), best of %d; ns per element (per pair over the list of a 20k lattice, "
              "%.1f pairs a row)\n", threads, trials, per_row);
  // One list for the table and the JSON: key, label, ns per element.
  const std::vector<std::tuple<const char*, const char*, double>> figures = {
      {"gather", "gather x_b over the list (F (x_a - x_b).x)", gather},
      {"gather_sqrt", "the same with sqrt(r^2)", gather_sqrt},
      {"refresh", "neighbour refresh (update, no rebuild)", refresh},
      {"sqrt_scalar", "sqrt, scalar", sqrt_scalar},
      {"sqrt_packed", "sqrt, two-wide packed", sqrt_packed},
      {"division", "division, two-wide", division},
      {"multiply_add", "multiply and add, two-wide", multiply_add}};
  nlohmann::json j = {{"benchmark", "gransph_bench --primitives"}, {"threads", threads}, {"trials", trials},
                      {"pairs_per_row", per_row}, {"sink", sink}};
  bool ok = std::isfinite(sink);
  for (const auto& [key, label, ns] : figures) {
    std::printf("  %-44s %6.2f", label, ns);
    if (std::string(key) == "refresh") std::printf("  (%.1f ns a row)", ns * per_row);
    std::printf("\n");
    j["ns_per_element"][key] = ns;
    ok = ok && ns > 0.0 && std::isfinite(ns);
  }
  std::ofstream(out) << j.dump(2) << "\n";
  std::printf("wrote %s\n", out.c_str());
  return ok ? 0 : 1;
}

}  // namespace gransph
