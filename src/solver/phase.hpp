#pragma once
// What the solver's phase files (solver.cpp, boundary.cpp, stress.cpp, momentum.cpp) share: the
// run-time options chosen once outside a loop, and the phase timers.
#include <type_traits>

#include <omp.h>

namespace gransph {

// f(b₁, b₂, …) with each run-time flag bᵢ as std::true_type or std::false_type: a loop templated on
// its options is instantiated for every combination and chosen once, outside the loop.
template <class F>
void with_options(F&& f) {
  f();
}
template <class F, class... Flags>
void with_options(F&& f, bool flag, Flags... rest) {
  auto bind = [&](auto value) {
    with_options([&](auto... tail) { f(value, tail...); }, rest...);
  };
  flag ? bind(std::true_type{}) : bind(std::false_type{});
}

// Adds the wall-clock time of its scope to `sink` (a PhaseTimes member).
struct Stopwatch {
  double& sink;
  double start = omp_get_wtime();
  ~Stopwatch() { sink += omp_get_wtime() - start; }
};

}  // namespace gransph
