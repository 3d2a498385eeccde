// Checkpoint/restart: the Solver's state out and back in (declared in solver.hpp).
#include <fmt/format.h>

#include "core/error.hpp"
#include "solver/solver.hpp"

namespace gransph {

template <int Dim>
SolverState Solver<Dim>::state() const {
  return {time_, last_dt_, steps_};
}

template <int Dim>
void Solver<Dim>::restore(const SolverState& s, Particles<Dim> particles) {
  if (slabs_) throw Error("a restart runs on one rank only in this version: run it without mpirun");
  const Particles<Dim>& q = particles;
  if (!(q.consistent() && q.size() == p_.size() && q.n_material == p_.n_material))
    throw Error(fmt::format("cannot restore: {} particles ({} material), this case builds {} ({} material)", q.size(),
                            q.n_material, p_.size(), p_.n_material));
  p_ = std::move(particles);
  time_ = s.time;
  last_dt_ = s.last_dt;
  steps_ = s.steps;
  build_neighbours();  // step() rebuilds them anyway; this keeps neighbour_pairs() current
}

template SolverState Solver<2>::state() const;
template SolverState Solver<3>::state() const;
template void Solver<2>::restore(const SolverState&, Particles<2>);
template void Solver<3>::restore(const SolverState&, Particles<3>);

}  // namespace gransph
