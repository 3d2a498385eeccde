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
  // Under MPI every rank restores the whole system (in the serial order) and keeps its slab of it.
  const Particles<Dim>& q = particles;
  std::size_t size = p_.size(), n_material = p_.n_material;
  if (slabs_) {
    const Communicator& comm = slabs_->comm();
    long owned = 0;
    for (std::size_t i = 0; i < p_.size(); ++i) owned += !ghost(i);
    size = static_cast<std::size_t>(comm.sum(owned));
    n_material = static_cast<std::size_t>(comm.sum(static_cast<long>(slabs_->owned_material())));
  }
  if (!(q.consistent() && q.size() == size && q.n_material == n_material))
    throw Error(fmt::format("cannot restore: {} particles ({} material), this case builds {} ({} material)", q.size(),
                            q.n_material, size, n_material));
  p_ = std::move(particles);
  if (slabs_) slabs_->distribute(p_);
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
