#pragma once
// The SPH time step (docs/method.md §2–4) in 2D (plane strain) or 3D: a short script of phases, each a
// public member that can be called (and tested) on its own:
//   kick–drift → neighbours → wall velocity → stress → wall stress → momentum → kick.
// Prescribed-motion cases (simple shear) have their own driver: drift → neighbours → prescribed
// velocity → stress. Works in the computational frame of the Bed (bed/bed.hpp): for a straight
// bed the bed-aligned frame, gravity g(sin θ, −cos θ[, 0]).
#include <algorithm>
#include <memory>
#include <optional>
#include <string>

#include "case/case.hpp"
#include "case/geometry.hpp"
#include "material/diffusion.hpp"
#include "material/material.hpp"
#include "parallel/slabs.hpp"
#include "solver/periodic.hpp"
#include "particles/particles.hpp"
#include "sph/kernel.hpp"
#include "sph/neighbours.hpp"

namespace gransph {

// The integrator state besides the particles: with the Particles arrays (in their current order)
// it is all a Solver needs to continue bit-identically (checkpoint/restart, solver_state.cpp).
struct SolverState {
  double time = 0.0, last_dt = 0.0;
  long steps = 0;
};

// The three bounds of docs/method.md §4 for the current state [s] (+∞ where a bound does not apply):
// acoustic C_cfl h/(c_p + |u|max), viscous C_visc ρ₀h²/η_max, force C_f √(h/|a|max).
struct StepLimits {
  double acoustic, viscous, force;
  double dt() const { return std::min(acoustic, std::min(viscous, force)); }
};

// What the ranks agree on at the end of a step (Solver::agree): the next step's limits and the
// largest interrupt signal requested on any rank (0: none).
struct Agreed {
  StepLimits limits;
  int signal;
};

// Wall-clock seconds spent per phase, summed over steps.
struct PhaseTimes {
  double neighbours = 0, boundary = 0, stress = 0, forces = 0, integration = 0;
  double total() const { return neighbours + boundary + stress + forces + integration; }
};

template <int Dim>
class Solver {
 public:
  using V = Vec<Dim>;
  using M = Mat<Dim>;
  // The case's particles from its builders; or `particles`, a hand-made set in place of them (one
  // rank, no periodic bed: a phase tested on its own), with no domain to leave.
  explicit Solver(const Case& c, std::optional<Particles<Dim>> particles = std::nullopt);

  // Advance by dt (≤ stable_dt()) with the case's driver.
  void step(double dt) { (this->*driver_)(dt); }
  // The drivers: the free dynamics of a collapse; the prescribed homogeneous simple shear.
  void step_collapse(double dt);
  void step_prescribed_shear(double dt);

  // The phases, in the order step_collapse calls them.
  void kick_drift(double dt);        // u += ½Δt a, x += Δt u (material); then the domain check
  void neighbours();                 // the in-support list (and the periodic reorder)
  void boundary_velocity();          // dummy velocities from the material (Adami et al. 2012)
  void stress_update(double dt);     // ∇u, density, Jaumann stress rate, plasticity, η
  void boundary_stress();            // dummy stresses from the material
  void accelerations();              // momentum: ∇·σ/ρ, the diffusive term, the bed friction, g
  void kick(double dt);              // u += ½Δt a
  // Largest stable step for the current state (docs/method.md §4): the smallest of step_limits().
  double stable_dt() const { return step_limits().dt(); }
  StepLimits step_limits() const;
  // After step(): the next step's limits and the largest `signal` over the ranks, and any error a
  // rank holds since the step (then every rank throws the lowest rank's message). Under MPI it is
  // the step's one reduction; on one rank errors were thrown at once.
  Agreed agree(int signal) const;

  // This rank's particles: under MPI its slab's and the ghosts, on a periodic bed with the images
  // (ghost() tells them apart).
  const Particles<Dim>& particles() const { return p_; }
  Particles<Dim>& particles() { return p_; }
  // Every particle in the serial order: particles() on one rank (without the images of a periodic
  // bed); under MPI gathered on rank 0 (empty elsewhere; every rank must call it).
  const Particles<Dim>& all_particles();
  // The end of a run: the material's x, mass and ρ (what a deposit profile reads): particles() on
  // one rank; under MPI this rank's owned material with those fields only (Slabs::owned_material).
  const Particles<Dim>& final_material_positions_and_volumes();
  bool ghost(std::size_t i) const { const std::uint8_t* g = ghosts(); return g && g[i]; }
  // The decomposition under MPI (more than one rank); nullptr on one rank.
  const Slabs<Dim>* slabs() const { return slabs_.get(); }
  // Per particle, whether it is a ghost (nullptr: no ghosts): under MPI another rank's, on a periodic
  // bed an image (solver/periodic.hpp). The phases compute owned particles only: a ghost's values
  // come from its owner.
  const std::uint8_t* ghosts() const {
    return slabs_ ? slabs_->ghost().data() : periodic_ ? periodic_->image().data() : nullptr;
  }
  const Material& material() const { return material_; }
  const Kernel& kernel() const { return kernel_; }
  const Domain& domain() const { return domain_; }
  const Bed& bed() const { return *bed_; }
  double time() const { return time_; }
  long steps() const { return steps_; }
  double p_wave_speed() const { return c_p_; }
  V gravity() const { return gravity_; }
  const PhaseTimes& timers() const { return timers_; }
  std::size_t neighbour_pairs() const { return nbr_.pairs(); }
  long neighbour_builds() const { return nbr_.builds(); }  // builds of the candidates so far
  double last_dt() const { return last_dt_; }
  static constexpr double neighbour_skin_ratio = 0.1;  // the neighbour list's skin / kernel support

  // Checkpoint/restart (solver_state.cpp): the integrator state, and continuing from a saved
  // state and particles (which must come from a Solver of the same case; checked for shape).
  SolverState state() const;
  // Under MPI `particles` are this rank's part of the checkpoint (any part: they go to their
  // owners) and `keys` their serial-order keys; the shape is checked over all ranks.
  void restore(const SolverState& s, Particles<Dim> particles, std::vector<std::uint64_t> keys = {});

 private:
  // Fresh build of the neighbour list (after a reorder or a change of the particle arrays).
  void build_neighbours();
  // The neighbour list for the current positions (Verlet skin: rebuilt only when needed).
  void update_neighbours();
  void prescribe_shear_velocity();
  // The pair sums of stress_update() and accelerations(), templated on the options they branch on.
  template <bool Summation, bool Corrected, bool StressDiffusion, class Model>
  void velocity_gradient_and_stress(double dt, const Model& material);
  template <bool Viscous, bool Artificial>
  void momentum();
  void advance_clock(double dt) { time_ += dt, last_dt_ = dt, ++steps_; }
  void check_domain() const;
  std::string domain_error(std::size_t bad) const;
  // A check that failed: on one rank `message` is thrown as a SimulationError at once; under MPI
  // the rank holds it (the first only) until the next reduction, which every rank makes, and
  // `raise_held` throws the lowest rank's message on every rank when any rank holds one. Fewer
  // collectives per step: the domain check rides on the displacement's, the stress check on agree's.
  void fail(const std::string& message) const;
  void raise_held(bool any_rank_holds) const;
  // The largest |u|², |a|², η over this rank's owned material (no reduction), and the limits of them;
  // agree() reduces them with the signal and the held error in one call.
  enum class StepMax { speed2, acceleration2, eta, signal, held_error, count };
  using StepMaxima = Named<StepMax>;
  StepMaxima local_maxima() const;
  StepLimits limits_of(const StepMaxima& m) const;
  // Under MPI (and on a periodic bed): the ghosts get their owners' values of the fields the next
  // phase reads (one of halo_'s sets).
  void forward(FieldSet fields, Ghosts which) {
    if (slabs_) slabs_->forward(p_, fields, which);
    else if (periodic_) periodic_->forward(p_, fields, which);
  }
  void parallel_neighbours();
  void periodic_neighbours();
  // The material in cell order for cache locality (the boundary already is; the images are not there).
  void reorder_material();
  // f(i) for each material particle and each boundary row of the neighbour list (in parallel): the
  // particles whose per-particle values a pair sum can read.
  template <class F>
  void for_listed(F&& f) const {
    const std::size_t n = p_.n_material;
    const std::vector<std::uint32_t>& rows = nbr_.boundary_rows();
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < n + rows.size(); ++k) f(k < n ? k : rows[k - n]);
  }
  // The condition of dummy particle d: the side walls' in 3D (normal along z), else the bed's.
  BedCondition condition_of(std::size_t d) const {
    if constexpr (Dim == 3)
      if (p_.wall_normal(d).z() != 0.0) return side_condition_;
    return condition_;
  }

  Case case_data_;
  Material material_;
  DiffusionParameters diffusion_;
  Kernel kernel_;
  std::shared_ptr<const Bed> bed_;  // the case's (Case::bed)
  Domain domain_;
  Particles<Dim> p_;
  NeighbourList<Dim> nbr_;
  void (Solver::*driver_)(double);
  BedCondition condition_, side_condition_;
  V gravity_;
  double c_p_, h_, rho0_, tan_bed_friction_;
  bool corrected_gradient_, summation_density_;
  mutable std::string held_error_;  // under MPI: fail()'s message until the next reduction
  double busy_at_migrate_ = 0.0;    // under MPI: timers_.total() at the last migration
  double time_ = 0.0, last_dt_ = 0.0;
  double last_stress_dt_ = 0.0;  // the step of the last stress_update (the channel walls' limit)
  long steps_ = 0;
  std::vector<double> drho_dt_;
  std::vector<M> s_rho2_;  // σ/ρ² in the dimension's space per particle, scratch of accelerations()
  std::vector<double> volume_;           // m/ρ per particle, scratch of stress_update() and accelerations()
  std::vector<Tensor3> sigma_new_;       // updated stress, scratch of stress_update()
  std::vector<std::uint32_t> order_;     // scratch of the periodic reorder
  std::vector<double> reorder_scratch_;  // scratch of Particles::reorder
  PhaseTimes timers_;
  std::unique_ptr<Slabs<Dim>> slabs_;  // under MPI (more than one rank) only
  std::unique_ptr<PeriodicImages<Dim>> periodic_;  // on a periodic bed (one rank) only
  // What each phase forwards to the ghosts, resolved from the registry's names once.
  struct Halos {
    FieldSet moved = FieldSet::of<Dim>({"x", "u"});              // kick_drift's
    FieldSet wall_velocity = FieldSet::of<Dim>({"u"});           // boundary_velocity's
    FieldSet stress = FieldSet::of<Dim>({"sigma", "eta"});       // what the momentum sum reads
    FieldSet gradient = FieldSet::of<Dim>({"velocity_gradient"});  // the reconstructed viscosity's
    FieldSet density_stress = FieldSet::of<Dim>({"rho", "sigma"});  // stress_update's
  };
  const Halos halo_;
  Particles<Dim> gathered_;            // all_particles() under MPI and on a periodic bed
};

extern template class Solver<2>;
extern template class Solver<3>;

}  // namespace gransph
