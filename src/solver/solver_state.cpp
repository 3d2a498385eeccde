// Checkpoint/restart: the Solver's state out and back in (declared in solver.hpp).
#include <fmt/format.h>

#include "core/error.hpp"
#include "solver/solver.hpp"

namespace gransph {

SolverState Solver::state() const { return {time_, last_dt_, steps_}; }

void Solver::restore(const SolverState& s, Particles particles) {
  const Particles& q = particles;
  const std::size_t n = q.size(), nm = q.n_material;
  const bool shape_ok = n == p_.size() && nm == p_.n_material && q.u.size() == n && q.mass.size() == n &&
                        q.rho.size() == n && q.sigma.size() == n && q.id.size() == n && q.normal.size() == n &&
                        q.x0.size() == nm && q.a.size() == nm && q.plastic_strain.size() == nm &&
                        q.eta.size() == nm && q.strain_rate_norm.size() == nm;
  if (!shape_ok)
    throw Error(fmt::format("cannot restore: {} particles ({} material), this case builds {} ({} material)", n, nm,
                            p_.size(), p_.n_material));
  p_ = std::move(particles);
  time_ = s.time;
  last_dt_ = s.last_dt;
  steps_ = s.steps;
  build_neighbours();  // step() rebuilds them anyway; this keeps neighbour_pairs() current
}

}  // namespace gransph
