#include "solver/solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>


#include <fmt/format.h>
#include <omp.h>

#include "core/error.hpp"
#include "parallel/communicator.hpp"
#include "reference/analytic.hpp"
#include "solver/phase.hpp"

namespace gransph {

template <int Dim>
Solver<Dim>::Solver(const Case& c, std::optional<Particles<Dim>> given)
    : case_data_(c),
      material_(Material::from_case(c)),
      diffusion_{c.diffusion_model, c.eta_min, c.eta_max, Dim, std::sin(c.friction_angle * reference::degree)},
      kernel_(c.kernel_type, c.smoothing_length(), Dim),
      bed_(bed_of(c)),
      driver_(c.setup_kind == Setup::simple_shear ? &Solver::step_prescribed_shear : &Solver::step_collapse),
      condition_(c.bed_condition),
      side_condition_(c.side_wall_condition),
      gravity_(V::Zero()),
      c_p_(material_.p_wave_speed(c.density)),
      h_(c.smoothing_length()),
      rho0_(c.density),
      tan_bed_friction_(std::tan(c.bed_friction_angle * reference::degree)),
      corrected_gradient_(c.corrected_gradient),
      summation_density_(c.summation_density) {
  const bool shear = c.setup_kind == Setup::simple_shear;
  if (!shear) gravity_ = bed_->template gravity<Dim>(c.gravity);
  nbr_.set_skin(neighbour_skin_ratio * kernel_.support());
  // The bed and walls stay put (the shear frame moves with the flow): the list keeps their cells,
  // and lists only the boundary rows next to the material (boundary_rows(), read below).
  nbr_.set_static_boundary(!shear);
  // The case's particles, with the density that carries each one's initial stress (the state
  // pressure's ρ_c(1 + p₀/K)) at the lattice's volume.
  auto build = [&](Particles<Dim> p) {
    if (given) {
      constexpr double inf = std::numeric_limits<double>::infinity();
      domain_ = Domain{-inf, inf, -inf, -inf, inf, 0};
      return std::move(*given);
    }
    p = build_particles<Dim>(c, *bed_, domain_, std::move(p));
    for (std::size_t a = 0; a < p.n_material; ++a) {
      const double rho = material_.initial_density(p.sigma[a], p.rho[a]);
      if (rho != p.rho[a]) p.mass[a] *= rho / p.rho[a], p.rho[a] = rho;
    }
    return p;
  };
  const Communicator& comm = Communicator::world();
  if (given && (comm.parallel() || c.periodic))
    throw Error("a hand-made particle set runs on one rank, on a bed that is not periodic");
  if (comm.parallel()) {
    if (shear)
      throw Error(fmt::format("simple shear runs on one rank only (started with {} ranks): run it without mpirun",
                              comm.size()));
    if (c.periodic)
      throw Error(fmt::format("a periodic bed (bed.periodic) runs on one rank for now (started with {} ranks): run it "
                              "without mpirun", comm.size()));
    // The halo: the search radius and a margin for round-off (a cell of that size straddling a
    // slab edge must lie within it on both sides: parallel/slabs.hpp).
    slabs_ = std::make_unique<Slabs<Dim>>(comm, 1.01 * (kernel_.support() + nbr_.skin()),
                                          decomposition_of(c.decomposition));
    // Each rank builds only its share, keyed by where the serial first sort into cells (below) puts it.
    slabs_->distribute_built(p_, build, kernel_.support() + nbr_.skin(), c.particle_spacing);
  } else {
    p_ = build(Particles<Dim>{});
    // Cell order from the start: boundary particles never move, so they stay sorted.
    nbr_.sort_into_cells(p_.x, kernel_);
    std::vector<std::uint32_t>& order = order_;
    order.reserve(p_.size());
    for (auto i : nbr_.cell_order()) if (i < p_.n_material) order.push_back(i);
    for (auto i : nbr_.cell_order()) if (i >= p_.n_material) order.push_back(i);
    p_.reorder(order, reorder_scratch_);
    if (c.periodic) {
      // The images cover the search radius (and round-off); the material wraps, so no end to leave by.
      periodic_ = std::make_unique<PeriodicImages<Dim>>(c.length, 1.01 * (kernel_.support() + nbr_.skin()));
      domain_.smin = -std::numeric_limits<double>::infinity(), domain_.smax = std::numeric_limits<double>::infinity();
      periodic_->attach(p_);
    }
  }
  drho_dt_.assign(p_.n_material, 0.0);
  build_neighbours();
  // The initial state: at rest, η from a zero strain rate (the upper clip), accelerations of σ⁰.
  material_.visit([&](const auto& m) {
    for (std::size_t a = 0; a < p_.n_material; ++a)
      p_.eta[a] = diffusion_coefficient(diffusion_, m, p_.sigma[a], Tensor3::Zero(), 0.0);
  });
  if (shear) {
    prescribe_shear_velocity();
  } else {
    boundary_velocity();
    boundary_stress();
    accelerations();
  }
}

template <int Dim>
void Solver<Dim>::build_neighbours() {
  Stopwatch sw{timers_.neighbours};
  nbr_.update(p_.x, p_.n_material, kernel_, true, summation_density_ ? &p_.mass : nullptr);
}

template <int Dim>
void Solver<Dim>::update_neighbours() {
  Stopwatch sw{timers_.neighbours};
  nbr_.update(p_.x, p_.n_material, kernel_, false, summation_density_ ? &p_.mass : nullptr);
}

template <int Dim>
typename Solver<Dim>::StepMaxima Solver<Dim>::local_maxima() const {
  const std::size_t n = p_.n_material;
  double umax2 = 0.0, amax2 = 0.0, eta_max = 0.0;
  const std::uint8_t* ghost = ghosts();
#pragma omp parallel for reduction(max : umax2, amax2, eta_max)
  for (std::size_t a = 0; a < n; ++a) {
    if (ghost && ghost[a]) continue;
    umax2 = std::max(umax2, p_.u[a].squaredNorm());
    amax2 = std::max(amax2, p_.a[a].squaredNorm());
    eta_max = std::max(eta_max, p_.eta[a]);
  }
  StepMaxima m;
  m[StepMax::speed2] = umax2, m[StepMax::acceleration2] = amax2, m[StepMax::eta] = eta_max;
  return m;
}

template <int Dim>
StepLimits Solver<Dim>::limits_of(const StepMaxima& m) const {
  const double umax2 = m[StepMax::speed2], amax2 = m[StepMax::acceleration2], eta_max = m[StepMax::eta];
  const Case& c = case_data_;
  constexpr double none = std::numeric_limits<double>::infinity();
  StepLimits l;
  l.acoustic = c.cfl * h_ / (c_p_ + std::sqrt(umax2));
  l.viscous = eta_max > 0.0 ? c.cfl_viscous * rho0_ * h_ * h_ / eta_max : none;
  l.force = amax2 > 0.0 ? c.cfl_force * std::sqrt(h_ / std::sqrt(amax2)) : none;
  return l;
}

template <int Dim>
StepLimits Solver<Dim>::step_limits() const {
  StepMaxima m = local_maxima();
  if (slabs_) slabs_->comm().max(m);
  return limits_of(m);
}

template <int Dim>
Agreed Solver<Dim>::agree(int signal) const {
  StepMaxima m = local_maxima();
  m[StepMax::signal] = signal, m[StepMax::held_error] = held_error_.empty() ? 0.0 : 1.0;
  if (slabs_) slabs_->comm().max(m);
  raise_held(m[StepMax::held_error] > 0.0);
  return {limits_of(m), static_cast<int>(m[StepMax::signal])};
}

template <int Dim>
void Solver<Dim>::step_prescribed_shear(double dt) {
  {
    Stopwatch sw{timers_.integration};
#pragma omp parallel for
    for (std::size_t i = 0; i < p_.size(); ++i) p_.x[i] += dt * p_.u[i];
  }
  update_neighbours();
  prescribe_shear_velocity();
  stress_update(dt);
  advance_clock(dt);
}

template <int Dim>
void Solver<Dim>::step_collapse(double dt) {
  kick_drift(dt);
  neighbours();
  boundary_velocity();
  stress_update(dt);
  boundary_stress();
  accelerations();
  kick(dt);
  advance_clock(dt);
}

template <int Dim>
void Solver<Dim>::kick_drift(double dt) {
  {
    Stopwatch sw{timers_.integration};
    // Kick (half) and drift (docs/method.md §4: kick–drift–kick leapfrog)
    const std::size_t n = p_.n_material;
    const std::uint8_t* ghost = ghosts();
#pragma omp parallel for
    for (std::size_t a = 0; a < n; ++a) {
      if (ghost && ghost[a]) continue;
      p_.u[a] += 0.5 * dt * p_.a[a];
      p_.x[a] += dt * p_.u[a];
    }
  }
  check_domain();
}

template <int Dim>
void Solver<Dim>::reorder_material() {
  const std::size_t n = p_.n_material;
  {
    Stopwatch sw{timers_.neighbours};
    nbr_.sort_into_cells(p_.x, kernel_);
  }
  std::vector<std::uint32_t>& order = order_;  // kept: no allocation in the step loop
  order.clear();
  for (auto i : nbr_.cell_order()) if (i < n) order.push_back(i);
  for (std::size_t i = n; i < p_.size(); ++i) order.push_back(static_cast<std::uint32_t>(i));
  p_.reorder(order, reorder_scratch_);
}

template <int Dim>
void Solver<Dim>::neighbours() {
  if (slabs_) return parallel_neighbours();
  if (periodic_) return periodic_neighbours();
  const int every = case_data_.reorder_interval;
  if (every > 0 && steps_ > 0 && steps_ % every == 0) {
    // The order is a function of the positions only; the list is rebuilt for the new indices.
    reorder_material();
    build_neighbours();
  } else {
    update_neighbours();
  }
}

// neighbours() on a periodic bed: the images made anew from the real particles, wrapped into the
// period (solver/periodic.hpp). The list rebuilds itself when the count changed or a particle
// jumped (a wrap); else the candidates stay valid for the new positions, whichever particle an
// index now copies (no index has moved skin/2 since the build).
template <int Dim>
void Solver<Dim>::periodic_neighbours() {
  const int every = case_data_.reorder_interval;
  const bool reorder = every > 0 && steps_ > 0 && steps_ % every == 0;
  {
    Stopwatch sw{timers_.neighbours};
    periodic_->detach(p_);
    periodic_->wrap(p_);
  }
  if (reorder) reorder_material();
  {
    Stopwatch sw{timers_.neighbours};
    periodic_->attach(p_);
  }
  if (reorder) build_neighbours();
  else update_neighbours();
}

// neighbours() under MPI: at a build of the candidates (some particle moved skin/2, or the periodic
// reorder) the owned particles migrate and the ghosts are made anew; else the ghosts' positions.
template <int Dim>
void Solver<Dim>::parallel_neighbours() {
  const int every = case_data_.reorder_interval;
  const bool reorder = every > 0 && steps_ > 0 && steps_ % every == 0;
  // Sooner than the list's own 0.49 skin: then the list never rebuilds on its own between migrations.
  const double limit = 0.45 * nbr_.skin();
  // One reduction: the displacement, and whether the domain check failed on any rank (raised on
  // all of them before a migration could meet a particle that left the domain).
  enum class Moved { displacement2, held_error, count };
  Named<Moved> m;
  m[Moved::displacement2] = slabs_->local_max_displacement2(p_.x);
  m[Moved::held_error] = held_error_.empty() ? 0.0 : 1.0;
  slabs_->comm().max(m);
  raise_held(m[Moved::held_error] > 0.0);
  try {
    if (reorder || !(m[Moved::displacement2] < limit * limit)) {
      {
        const double busy = timers_.total() - busy_at_migrate_;  // the phases since the last migrate
        Stopwatch sw{timers_.neighbours};
        slabs_->migrate(p_, busy);
        if (reorder) slabs_->rekey(p_, kernel_.support() + nbr_.skin());
      }
      build_neighbours();
      busy_at_migrate_ = timers_.total();
    } else {
      forward(halo_.moved, Ghosts::material);  // from kick_drift (a migration sends every field)
      update_neighbours();
    }
  } catch (const SimulationError& e) {
    // The list's own checks (a position not finite, a particle flown far) are this rank's alone,
    // after the domain check every rank made together: stop them all rather than leave them waiting.
    slabs_->comm().abort(std::string("simulation failed: ") + e.what(), 3);
  }
}

template <int Dim>
const Particles<Dim>& Solver<Dim>::all_particles() {
  if (periodic_) return gathered_ = periodic_->real(p_);
  if (!slabs_) return p_;
  gathered_ = slabs_->gather(p_);
  return gathered_;
}

template <int Dim>
const Particles<Dim>& Solver<Dim>::final_material_positions_and_volumes() {
  if (periodic_) return gathered_ = periodic_->real(p_);
  if (!slabs_) return p_;
  gathered_ = slabs_->owned_material(p_, {"x", "mass", "rho"});  // (the profile is reduced over the ranks)
  return gathered_;
}

template <int Dim>
void Solver<Dim>::fail(const std::string& message) const {
  if (!slabs_) throw SimulationError(message);
  if (held_error_.empty()) held_error_ = message;
}

template <int Dim>
void Solver<Dim>::raise_held(bool any_rank_holds) const {
  if (any_rank_holds) throw SimulationError(slabs_->comm().first_error(held_error_));
}

template <int Dim>
void Solver<Dim>::kick(double dt) {
  Stopwatch sw{timers_.integration};
  const std::size_t n = p_.n_material;
  const std::uint8_t* ghost = ghosts();
#pragma omp parallel for
  for (std::size_t a = 0; a < n; ++a)
    if (!(ghost && ghost[a])) p_.u[a] += 0.5 * dt * p_.a[a];
}

template <int Dim>
void Solver<Dim>::prescribe_shear_velocity() {
  // u_x = γ̇ y: homogeneous simple shear of the block and its frame.
  const double rate = case_data_.shear_rate;
#pragma omp parallel for
  for (std::size_t i = 0; i < p_.size(); ++i) {
    p_.u[i].setZero();
    p_.u[i][0] = rate * p_.x[i].y();
  }
}







template <int Dim>
void Solver<Dim>::check_domain() const {
  // Where the material is, relative to the bed (Bed::local): along it (s), above it (n), across.
  const std::size_t n = p_.n_material;
  std::size_t bad = n;
  const Domain& d = domain_;
  const std::uint8_t* ghost = ghosts();
#pragma omp parallel for reduction(min : bad)
  for (std::size_t a = 0; a < n; ++a) {
    if (ghost && ghost[a]) continue;  // its owner checks it
    const V& x = p_.x[a];
    bool out = !x.allFinite() || !p_.u[a].allFinite();
    if (!out) {
      const BedPoint b = bed_->template local<Dim>(x);
      out = !(b.s >= d.smin && b.s <= d.smax && b.n >= d.nmin);  // (NaN off a surface's data: out)
    }
    if constexpr (Dim == 3) out = out || x.z() < d.zmin || x.z() > d.zmax;
    if (out) bad = std::min(bad, a);
  }
  if (bad < n) fail(domain_error(bad));  // under MPI raised at the displacement's reduction
}

template <int Dim>
std::string Solver<Dim>::domain_error(std::size_t bad) const {
  const Domain& d = domain_;
  const V& x = p_.x[bad];
  std::string what, cause;
  const bool finite = x.allFinite() && p_.u[bad].allFinite();
  const BedPoint b = finite ? bed_->template local<Dim>(x) : BedPoint{0.0, 0.0};
  if (!finite) {
    what = "a non-finite position or velocity";
    cause = "the run became unstable: a time step too large (lower numerics.cfl) or a spacing too coarse";
  } else if (const Surface* s = bed_->surface(); s && !(b.s >= d.smin && b.s <= d.smax && x[Dim - 1] >= d.zmin &&
                                                       x[Dim - 1] <= d.zmax && !std::isnan(b.n))) {
    const Eigen::Vector2d m = s->map_of(Eigen::Vector3d(x[0], x[1], x[Dim - 1]));
    what = fmt::format("left the DEM (at map ({:.7g}, {:.7g}){})", m.x(), m.y(),
                       std::isnan(b.n) ? ", over its edge or cells with no data" : "");
    cause = "the DEM is too small for this runout: widen bed.surface_window (or fill no-data cells)";
  } else if (b.s > d.smax) {
    what = fmt::format("passed the end of the bed ({:.4g} m along the bed > {:.4g} m)", b.s, d.smax);
    cause = "the bed is too short for this runout: lengthen bed.length";
  } else if (Dim == 3 && (x[Dim - 1] < d.zmin || x[Dim - 1] > d.zmax)) {
    what = fmt::format("left the bed across its edge (z = {:.4g} m, outside [{:.4g}, {:.4g}] m)", x[Dim - 1], d.zmin,
                       d.zmax);
    cause = case_data_.side_walls ? "a side wall that did not hold it (time step too large)"
                                  : "the bed is too narrow for this spreading: widen bed.width (or set bed.side_walls)";
  } else if (b.s < d.smin && case_data_.column_shape == ColumnShape::cylinder) {
    what = fmt::format("passed the upslope end of the bed ({:.4g} m along the bed < {:.4g} m)", b.s, d.smin);
    cause = "the bed is too short for this spreading (the cylinder stands in its middle): lengthen bed.length";
  } else if (b.s < d.smin && !case_data_.back_wall) {
    what = fmt::format("passed the upslope end of the bed ({:.4g} m along the bed < {:.4g} m)", b.s, d.smin);
    cause = "the bed begins too close behind the column and has no back wall: move column.position down the bed, "
            "or set bed.back_wall = true";
  } else if (b.s < d.smin && b.n >= 0.0) {
    what = fmt::format("left the domain behind the back wall, over or through it ({:.4g} m along the bed, {:.4g} m "
                       "above it)", b.s, b.n);
    cause = "material thrown over the wall (raise bed.wall_height) or a wall that did not hold it (time step too large)";
  } else {
    what = fmt::format("gone through the bed or wall ({:.4g} m along the bed, {:.4g} m above it)", b.s, b.n);
    cause = "the boundary did not hold it: a time step too large or too few dummy layers";
  }
  return fmt::format("at t = {:.6g} s (step {}): particle {} has {}; likely cause: {}", time_, steps_ + 1, p_.id[bad],
                     what, cause);
}

template class Solver<2>;
template class Solver<3>;

}  // namespace gransph
