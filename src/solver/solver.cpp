#include "solver/solver.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <malloc.h>

#include <fmt/format.h>
#include <omp.h>

#include "core/error.hpp"
#include "parallel/communicator.hpp"

namespace gransph {

namespace {
constexpr double deg = M_PI / 180.0;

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

struct Stopwatch {
  double& sink;
  double start = omp_get_wtime();
  ~Stopwatch() { sink += omp_get_wtime() - start; }
};

}  // namespace

template <int Dim>
Solver<Dim>::Solver(const Case& c)
    : case_data_(c),
      material_(Material::from_case(c)),
      diffusion_{c.diffusion_model, c.eta_min, c.eta_max, Dim, std::sin(c.friction_angle * deg)},
      kernel_(c.kernel_type, c.smoothing_length(), Dim),
      bed_(bed_of(c)),
      driver_(c.setup_kind == Setup::simple_shear ? &Solver::step_prescribed_shear : &Solver::step_collapse),
      condition_(c.bed_condition),
      side_condition_(c.side_wall_condition),
      gravity_(V::Zero()),
      c_p_(material_.p_wave_speed(c.density)),
      h_(c.smoothing_length()),
      dx_(c.particle_spacing),
      rho0_(c.density),
      tan_bed_friction_(std::tan(c.bed_friction_angle * deg)),
      corrected_gradient_(c.corrected_gradient),
      summation_density_(c.summation_density) {
  const bool shear = c.setup_kind == Setup::simple_shear;
  if (!shear) gravity_ = bed_.template gravity<Dim>(c.gravity);
  nbr_.set_skin(neighbour_skin_ratio * kernel_.support());
  // The case's particles, with the density that carries each one's initial stress (the state
  // pressure's ρ_c(1 + p₀/K)) at the lattice's volume.
  auto build = [&](Particles<Dim> p) {
    p = build_particles<Dim>(c, bed_, domain_, std::move(p));
    for (std::size_t a = 0; a < p.n_material; ++a) {
      const double rho = material_.initial_density(p.sigma[a], p.rho[a]);
      if (rho != p.rho[a]) p.mass[a] *= rho / p.rho[a], p.rho[a] = rho;
    }
    return p;
  };
  const Communicator& comm = Communicator::world();
  if (comm.parallel()) {
    if (bed_.surface())
      throw Error(fmt::format("a bed on a DEM (bed.surface_file) runs on one rank for now (started with {} ranks; its "
                              "hazard maps are gathered on one): run it without mpirun", comm.size()));
    if (shear)
      throw Error(fmt::format("simple shear runs on one rank only (started with {} ranks): run it without mpirun",
                              comm.size()));
    // The halo: the search radius and a margin for round-off (a cell of that size straddling a
    // slab edge must lie within it on both sides: parallel/slabs.hpp).
    slabs_ = std::make_unique<Slabs<Dim>>(comm, 1.01 * (kernel_.support() + nbr_.skin()));
    // Each rank builds only its share, keyed by where the serial first sort into cells (below) puts it.
    slabs_->distribute_built(p_, build, kernel_.support() + nbr_.skin(), dx_);
  } else {
    p_ = build(Particles<Dim>{});
    // Cell order from the start: boundary particles never move, so they stay sorted.
    nbr_.sort_into_cells(p_.x, kernel_);
    std::vector<std::uint32_t>& order = order_;
    order.reserve(p_.size());
    for (auto i : nbr_.cell_order()) if (i < p_.n_material) order.push_back(i);
    for (auto i : nbr_.cell_order()) if (i >= p_.n_material) order.push_back(i);
    p_.reorder(order, reorder_scratch_);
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
void Solver<Dim>::local_maxima(double m[3]) const {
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
  m[0] = umax2, m[1] = amax2, m[2] = eta_max;
}

template <int Dim>
StepLimits Solver<Dim>::limits_of(const double m[3]) const {
  const double umax2 = m[0], amax2 = m[1], eta_max = m[2];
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
  double m[3];
  local_maxima(m);
  if (slabs_) slabs_->comm().max(m, 3);
  return limits_of(m);
}

template <int Dim>
Agreed Solver<Dim>::agree(int signal) const {
  double m[5];
  local_maxima(m);
  m[3] = signal, m[4] = held_error_.empty() ? 0.0 : 1.0;
  if (slabs_) slabs_->comm().max(m, 5);
  raise_held(m[4] > 0.0);
  return {limits_of(m), static_cast<int>(m[3])};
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
void Solver<Dim>::neighbours() {
  if (slabs_) return parallel_neighbours();
  const std::size_t n = p_.n_material;
  const int every = case_data_.reorder_interval;
  if (every > 0 && steps_ > 0 && steps_ % every == 0) {
    // Keep material particles in cell order for cache locality (boundary already is). The
    // order is a function of the positions only; the list is rebuilt for the new indices.
    {
      Stopwatch sw{timers_.neighbours};
      nbr_.sort_into_cells(p_.x, kernel_);
    }
    std::vector<std::uint32_t>& order = order_;  // kept: no allocation in the step loop
    order.clear();
    for (auto i : nbr_.cell_order()) if (i < n) order.push_back(i);
    for (std::size_t i = n; i < p_.size(); ++i) order.push_back(static_cast<std::uint32_t>(i));
    p_.reorder(order, reorder_scratch_);
    build_neighbours();
  } else {
    update_neighbours();
  }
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
  double m[2] = {slabs_->local_max_displacement2(p_.x), held_error_.empty() ? 0.0 : 1.0};
  slabs_->comm().max(m, 2);
  raise_held(m[1] > 0.0);
  try {
    if (reorder || !(m[0] < limit * limit)) {
      {
        const double busy = timers_.total() - busy_at_migrate_;  // the phases since the last migrate
        Stopwatch sw{timers_.neighbours};
        slabs_->migrate(p_, busy);
        if (reorder) slabs_->rekey(p_, kernel_.support() + nbr_.skin());
      }
      build_neighbours();
      busy_at_migrate_ = timers_.total();
    } else {
      forward({"x", "u"}, Ghosts::material);  // from kick_drift (a migration sends every field)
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
  if (!slabs_) return p_;
  gathered_ = slabs_->gather(p_);
  return gathered_;
}

template <int Dim>
const Particles<Dim>& Solver<Dim>::final_material_positions_and_volumes() {
  if (!slabs_) return p_;
  std::initializer_list<const char*> fields = {"x", "mass", "rho"};
  Communicator::Bytes mine = slabs_->pack_material(p_, fields);
  p_ = Particles<Dim>{}, nbr_ = NeighbourList<Dim>{};
  for (auto* v : {&drho_dt_, &volume_, &reorder_scratch_}) *v = std::vector<double>{};
  s_rho2_ = {}, sigma_new_ = {}, order_ = {};
  malloc_trim(0);  // the freed pages go back to the system, not only to the heap
  gathered_ = slabs_->gather_packed(std::move(mine), fields);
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
void Solver<Dim>::boundary_velocity() {
  Stopwatch sw{timers_.boundary};
  // Dummy velocity from the Shepard-interpolated material velocity ũ (Adami et al. 2012):
  // no-slip (and friction) u_d = −ũ, free-slip u_d = ũ mirrored in the wall.
  const std::size_t n = p_.n_material, N = p_.size();
  const std::uint8_t* ghost = ghosts();
#pragma omp parallel for schedule(static)
  for (std::size_t d = n; d < N; ++d) {
    if (ghost && ghost[d]) continue;
    V sum = V::Zero();
    double wsum = 0.0;
    for (auto q = nbr_.begin(d); q < nbr_.end(d); ++q) {
      const auto b = nbr_.j(q);
      const double w = nbr_.W(q);
      sum += w * p_.u[b];
      wsum += w;
    }
    if (wsum <= 0.0) {
      p_.u[d].setZero();
      continue;
    }
    const V u_tilde = sum / wsum;
    if (condition_of(d) == BedCondition::free_slip) {
      const V& nrm = p_.normal[d];
      p_.u[d] = u_tilde - 2.0 * u_tilde.dot(nrm) * nrm;
    } else {
      p_.u[d] = -u_tilde;
    }
  }
}

// Velocity gradient (∇u)_a = Σ_b V_b (u_b − u_a) ⊗ ∇_a W_ab and Dρ_a/Dt = Σ_b m_b u_ab·∇_a W_ab (or
// the summation density); then the stress update of each particle on its own. The options the
// pair sums branch on are template arguments: no test of them per pair.
template <int Dim>
template <bool Summation, bool Corrected, bool StressDiffusion, class Model>
void Solver<Dim>::velocity_gradient_and_stress(double dt, const Model& material) {
  const std::size_t n = p_.n_material;
  const double eta0 = material.shear_modulus() * dt;  // μ_e Δt (I&G 13)
  const bool moving_walls = case_data_.setup_kind == Setup::simple_shear;
  const double zeta_hc = case_data_.stress_diffusion * h_ * c_p_, eps = 0.01 * h_ * h_;
  // δ-SPH density diffusion δ h c_p ∇²(ρ − ρ_static) (Molteni & Colagrossi 2009, docs/method.md §6.1):
  // the geostatic difference of the state pressure's density, ρ_c (1 + 2K₀)/3 ρ₀ g_n y_ab/K (the mean
  // stress of σ_v = ρ₀ g depth with σ_h = σ_zz = K₀ σ_v), is removed, so the geostatic state is left alone.
  const double delta_hc = case_data_.density_diffusion * h_ * c_p_;
  // The geostatic state varies with the depth normal to the bed (y of the computational frame) only.
  const double static_drho =
      case_data_.critical_density * rho0_ * (1.0 + 2.0 * case_data_.k0) / (3.0 * material.bulk_modulus());
  const double g_normal = gravity_[1];
  const Substeps substeps{case_data_.substep_increment, case_data_.max_substeps};
  const auto& volume = volume_;
  auto& sigma_new = sigma_new_;
  const std::uint8_t* ghost = ghosts();
#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < n; ++a) {
    if (ghost && ghost[a]) continue;
    M grad_u = M::Zero(), A = M::Zero();
    Tensor3 laplace_sigma = Tensor3::Zero();
    double drho = 0.0;
    const V xa = p_.x[a], ua = p_.u[a];
    const Tensor3& sigma_a = p_.sigma[a];
    auto pair = [&](std::uint32_t q, auto wall) {
      const auto b = nbr_.j(q);
      const V x_ab = xa - p_.x[b];
      const double F = nbr_.F(q);
      const V gradW = F * x_ab;
      const V du = p_.u[b] - ua;
      const double V_b = volume[b];
      const V V_gradW = (V_b * F) * x_ab;  // V_b ∇W
      add_outer<Dim>(grad_u, du, V_gradW);  // grad_u += du ⊗ V_b ∇W
      // A −= x_ab ⊗ V_b ∇W = V_b F x_ab x_abᵀ: symmetric, its upper triangle only (filled below)
      if constexpr (Corrected) sub_outer_upper<Dim>(A, x_ab, V_gradW);
      if constexpr (StressDiffusion) {
        // ∇²σ_a ≈ 2 Σ_b V_b (σ_a − σ_b − Δσ_static)(x_ab·∇W)/(r² + 0.01h²) on the dynamic part: the
        // hydrostatic difference Δσ_static = −ρ₀ (g·x_ab) I is removed, so a geostatic state is left
        // alone where the support is cut by the free surface.
        const double r2 = x_ab.squaredNorm();
        Tensor3 d = sigma_a - p_.sigma[b];
        d.diagonal().array() += rho0_ * gravity_.dot(x_ab);
        laplace_sigma += (2.0 * V_b * F * r2 / (r2 + eps)) * d;
      }
      // Continuity sees the wall's own velocity (at rest), not the mirrored dummy velocity
      // (Adami et al. 2012): a particle sliding along the bed neither compresses nor dilates.
      // (The simple-shear frame moves with the prescribed field: its velocity is its own.)
      if constexpr (!Summation) {
        drho -= p_.mass[b] * (!wall || moving_walls ? du : V(-ua)).dot(gradW);
        if (!wall && delta_hc > 0.0) {
          const double r2 = x_ab.squaredNorm();
          const double d = p_.rho[a] - p_.rho[b] - static_drho * g_normal * x_ab[1];
          drho += delta_hc * 2.0 * V_b * F * r2 / (r2 + eps) * d;
        }
      }
    };
    auto q = nbr_.begin(a);
    if constexpr (Summation && !StressDiffusion) {
      // Two pairs at a time, as in momentum(): each quantity of the two side by side in one packed
      // register (lanes), the lanes' partial sums added at the end. The same terms as pair(); with
      // the summation density a wall pair is no different, so the whole row runs so.
      using L = Eigen::Array2d;
      std::array<L, Dim * Dim> grad_u2, A2;  // column-major: (i, j) at i + Dim j
      grad_u2.fill(L::Zero());
      A2.fill(L::Zero());
      for (; q + 1 < nbr_.end(a); q += 2) {
        const auto b0 = nbr_.j(q), b1 = nbr_.j(q + 1);
        const L V_F = L(volume[b0], volume[b1]) * L(nbr_.F(q), nbr_.F(q + 1));
        std::array<L, Dim> x_ab, du, V_gradW;
        for (int k = 0; k < Dim; ++k) {
          x_ab[k] = xa[k] - L(p_.x[b0][k], p_.x[b1][k]);
          du[k] = L(p_.u[b0][k], p_.u[b1][k]) - ua[k];
          V_gradW[k] = V_F * x_ab[k];
        }
        for (int j = 0; j < Dim; ++j)
          for (int i = 0; i < Dim; ++i) {
            grad_u2[i + Dim * j] += du[i] * V_gradW[j];
            if constexpr (Corrected)
              if (i <= j) A2[i + Dim * j] -= x_ab[i] * V_gradW[j];
          }
      }
      for (int k = 0; k < Dim * Dim; ++k) grad_u(k) = grad_u2[k][0] + grad_u2[k][1], A(k) = A2[k][0] + A2[k][1];
    }
    for (; q < nbr_.wall_begin(a); ++q) pair(q, std::false_type{});  // the rest
    for (; q < nbr_.end(a); ++q) pair(q, std::true_type{});
    // Free-surface summation density (as SPHinXsys): ρ = ρ_Σ + max(0, ρ_prev − ρ_Σ) ρ₀/ρ_prev
    // takes the summation ρ_Σ = Σ_b m_b W_ab (made with the neighbour list) where the support is
    // full and keeps ρ ≈ ρ₀ where it is cut by the free surface; stored as a rate so the update
    // below stays one formula.
    if constexpr (Summation) {
      const double rho_sum = nbr_.mass_sum(a), rho_prev = p_.rho[a];
      const double rho_new = rho_sum + std::max(0.0, rho_prev - rho_sum) * rho0_ / rho_prev;
      drho = (rho_new - rho_prev) / dt;
    }
    drho_dt_[a] = drho;
    // Kernel-gradient correction: exact for a linear velocity field, where A is well conditioned.
    if constexpr (Corrected) {
      A.template triangularView<Eigen::StrictlyLower>() = A.transpose();
      if (A.determinant() > 0.25) grad_u = grad_u * A.inverse();
    }
    // Of the dimension (plane strain in 2D: the z components are zero).
    const M strain_rate = 0.5 * (grad_u + grad_u.transpose());  // (I&G 4)
    const M spin = 0.5 * (grad_u - grad_u.transpose());         // (I&G 5)
    // Stress diffusion ζ h c_p ∇²σ (Feng et al. 2021, as GeoDualSPHysics and SPHinXsys) joins the
    // elastic trial, before the corrections.
    // The density at the step's end (as the loop after this one stores it) for the state pressure.
    const StressUpdate s = material.template update<Dim>(sigma_a, p_.rho[a] + dt * drho, strain_rate, spin, dt,
                                                         substeps, zeta_hc * laplace_sigma);
    // With the stress diffusion the neighbours still read the old σ_a: written back below.
    (StressDiffusion ? sigma_new[a] : p_.sigma[a]) = s.sigma;
    p_.plastic_strain[a] += s.plastic_strain_increment;
    p_.plastic_shear_rate[a] = s.plastic_shear_rate;
    p_.eta[a] = diffusion_coefficient<Dim>(diffusion_, material, s.sigma, strain_rate, eta0);
  }
}

template <int Dim>
void Solver<Dim>::stress_update(double dt) {
  last_stress_dt_ = dt;
  forward({"u"}, Ghosts::boundary);  // from boundary_velocity (x, ρ, σ: as forwarded since they changed)
  Stopwatch sw{timers_.stress};
  const std::size_t n = p_.n_material;
  drho_dt_.resize(n);  // under MPI the local count changes at migrations
  const bool stress_diffusion = case_data_.stress_diffusion > 0.0;
  if (stress_diffusion) sigma_new_.resize(n);
  auto& sigma_new = sigma_new_;
  // V_b = m_b/ρ_b of every particle, read by all its neighbours.
  volume_.resize(p_.size());
  auto& volume = volume_;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < p_.size(); ++i) volume[i] = p_.mass[i] / p_.rho[i];
  material_.visit([&](const auto& model) {
    with_options(
        [&](auto summation, auto corrected, auto diffusion) {
          velocity_gradient_and_stress<decltype(summation)::value, decltype(corrected)::value,
                                       decltype(diffusion)::value>(dt, model);
        },
        summation_density_, corrected_gradient_, stress_diffusion);
  });
  // Density and stress after every particle has read its neighbours' old values (I&G 1).
  std::size_t bad = n;
  const std::uint8_t* ghost = ghosts();
#pragma omp parallel for reduction(min : bad)
  for (std::size_t a = 0; a < n; ++a) {
    if (ghost && ghost[a]) continue;
    if (stress_diffusion) p_.sigma[a] = sigma_new[a];
    p_.rho[a] += dt * drho_dt_[a];
    const double ratio = p_.rho[a] / rho0_;
    if (!(ratio > 0.5 && ratio < 2.0) || !p_.sigma[a].allFinite()) bad = std::min(bad, a);
  }
  if (bad < n) {
    const bool stress_bad = !p_.sigma[bad].allFinite();
    fail(fmt::format(
        "at t = {:.6g} s (step {}): particle {} has {} — the run became unstable; likely cause: a time step "
        "too large for the stiffness (lower numerics.cfl) or a spacing too coarse for the flow",
        time_ + dt, steps_ + 1, p_.id[bad],
        stress_bad ? std::string("a non-finite stress")
                   : fmt::format("density {:.6g} kg/m^3, outside 0.5–2 × the initial {:.6g}", p_.rho[bad], rho0_)));
  }  // under MPI raised by agree(), after the step
}

template <int Dim>
void Solver<Dim>::boundary_stress() {
  forward({"rho", "sigma"}, Ghosts::material);  // from stress_update
  Stopwatch sw{timers_.boundary};
  // Dummy stress: Shepard-weighted material stress plus the gravity correction of Adami et al.
  // (2012), σ_d = (Σ σ_b W_db − I (g·Σ ρ_b x_db W_db)) / Σ W_db; mirrored in the wall for free-slip
  // so the wall carries no shear traction.
  const std::size_t n = p_.n_material, N = p_.size();
  const V g = gravity_;
  const std::uint8_t* ghost = ghosts();
  material_.visit([&](const auto& material) {
#pragma omp parallel for schedule(static)
  for (std::size_t d = n; d < N; ++d) {
    if (ghost && ghost[d]) continue;
    Tensor3 sum = Tensor3::Zero();
    double wsum = 0.0, head = 0.0;
    for (auto q = nbr_.begin(d); q < nbr_.end(d); ++q) {
      const auto b = nbr_.j(q);
      const V x_db = p_.x[d] - p_.x[b];
      const double w = nbr_.W(q);
      sum += w * p_.sigma[b];
      head += w * p_.rho[b] * g.dot(x_db);
      wsum += w;
    }
    if (wsum <= 0.0) {
      p_.sigma[d].setZero();
      continue;
    }
    Tensor3 s = sum / wsum;
    if (condition_of(d) == BedCondition::free_slip) {
      Tensor3 Q = Tensor3::Identity();
      Q.template topLeftCorner<Dim, Dim>() -= 2.0 * p_.normal[d] * p_.normal[d].transpose();
      s = Q * s * Q;
    }
    s.diagonal().array() -= head / wsum;
    // A wall cannot pull on a granular material: the extrapolated stress obeys a tension cut-off
    // and the yield surface (on a slope the gravity correction lowers the pressure at the
    // upslope wall and could otherwise turn it into tension).
    material.limit_wall_contact(s);
    p_.sigma[d] = s;
  }
  });
}

template <int Dim>
void Solver<Dim>::accelerations() {
  // σ of the walls from boundary_stress, η from stress_update (and σ of the material, unchanged
  // since boundary_stress: one exchange instead of two).
  forward({"sigma", "eta"}, Ghosts::all);
  Stopwatch sw{timers_.forces};
  const std::size_t n = p_.n_material;
  const bool viscous = diffusion_.model != Diffusion::none && diffusion_.model != Diffusion::artificial_viscosity;
  const bool artificial = diffusion_.model == Diffusion::artificial_viscosity;
  const bool contact = case_data_.contact_threshold > 0.0;
  const double contact_threshold = case_data_.contact_threshold, K = material_.bulk_modulus();
  // In-plane σ/ρ² and V = m/ρ (of the updated ρ) of every particle, read by all its neighbours.
  s_rho2_.resize(p_.size());
  volume_.resize(p_.size());
  auto& s_rho2 = s_rho2_;
  auto& volume = volume_;
#pragma omp parallel for
  for (std::size_t i = 0; i < p_.size(); ++i) {
    s_rho2[i] = in_space<Dim>(p_.sigma[i]) / (p_.rho[i] * p_.rho[i]);
    volume[i] = p_.mass[i] / p_.rho[i];
    // Contact pressure K (ρ/ρ₀ − 1 − threshold)₊: stress-free particles (tension cut) have
    // nothing else that keeps them apart, and would clump at free surfaces and cracks.
    if (i < n && contact) {
      const double excess = p_.rho[i] / rho0_ - 1.0 - contact_threshold;
      if (excess > 0.0) s_rho2[i].diagonal().array() -= K * excess / (p_.rho[i] * p_.rho[i]);
    }
  }

  with_options([&](auto viscous, auto artificial) {
    momentum<decltype(viscous)::value, decltype(artificial)::value>();
  }, viscous, artificial);
}

// The momentum sum of each material particle (I&G 2) with the diffusive term of its kind (template
// arguments: no test of it per pair), the bed friction, and gravity.
template <int Dim>
template <bool Viscous, bool Artificial>
void Solver<Dim>::momentum() {
  const std::size_t n = p_.n_material;
  const double eps = 0.01 * h_ * h_;
  const double av_alpha = case_data_.av_alpha, av_beta = case_data_.av_beta;
  const bool av_all_pairs = case_data_.av_pairs == "all";
  // The side walls of a quasi-2D channel (docs/method.md §6.4): Coulomb friction tan δ_w 2|σ_zz|/W per
  // unit volume against the velocity, at most what stops the particle within the step.
  const bool channel = Dim == 2 && case_data_.channel_width > 0.0 && last_stress_dt_ > 0.0;
  const double wall_grip = channel ? 2.0 * std::tan(case_data_.side_wall_friction_angle * deg) / case_data_.channel_width : 0.0;
  const double inv_dt = channel ? 1.0 / last_stress_dt_ : 0.0;
  const auto& s_rho2 = s_rho2_;
  const std::uint8_t* ghost = ghosts();
  const auto& volume = volume_;
#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < n; ++a) {
    if (ghost && ghost[a]) continue;
    V acc = V::Zero(), bed = V::Zero(), bed_normal = V::Zero();
    const V xa = p_.x[a], ua = p_.u[a];
    const M s_a = s_rho2[a];
    const double rho_a = p_.rho[a], eta_a = p_.eta[a], inv_rho_a = 1.0 / rho_a;
    // The force per unit mass from neighbour b (pair q), whose η is eta_b.
    auto force = [&](std::uint32_t q, std::uint32_t b, double eta_b) {
      const V x_ab = xa - p_.x[b];
      const double F = nbr_.F(q);
      const V gradW = F * x_ab;
      const double m_b = p_.mass[b];
      // (1/ρ ∇·σ)_a = Σ_b m_b (σ_a/ρ_a² + σ_b/ρ_b²)·∇_a W_ab
      V f = m_b * ((s_a + s_rho2[b]) * gradW);
      const V u_ab = ua - p_.u[b];
      const double r2 = x_ab.squaredNorm();
      if constexpr (Viscous) {
        // (1/ρ ∇·(η∇u))_a, Morris et al. (1997): Σ m_b (η_a+η_b)/(ρ_aρ_b) (x_ab·∇W)/(r²+0.01h²) u_ab,
        // with m_b/ρ_b = V_b and 1/ρ_a made once: one division per pair.
        f += (volume[b] * (eta_a + eta_b) * inv_rho_a * F * r2 / (r2 + eps)) * u_ab;
      } else if constexpr (Artificial) {
        const double ux = u_ab.dot(x_ab);
        if (ux < 0.0 || av_all_pairs) {
          const double mu = h_ * ux / (r2 + eps);
          const double Pi = (-av_alpha * c_p_ * mu + av_beta * mu * mu) / (0.5 * (rho_a + p_.rho[b]));
          f -= m_b * Pi * gradW;
        }
      }
      return f;
    };
    auto q = nbr_.begin(a);
    const auto wall = nbr_.wall_begin(a);
    if constexpr (!Artificial) {
      // Material neighbours two at a time: each quantity of the two pairs side by side in one
      // packed register (lanes 0 and 1, component by component: structure of arrays), the same
      // terms as force() below; the two lanes' partial sums are added at the end.
      using L = Eigen::Array2d;
      std::array<L, Dim> acc2;
      acc2.fill(L::Zero());
      for (; q + 1 < wall; q += 2) {
        const auto b0 = nbr_.j(q), b1 = nbr_.j(q + 1);
        const L F(nbr_.F(q), nbr_.F(q + 1));
        std::array<L, Dim> x_ab, gradW;
        for (int k = 0; k < Dim; ++k) {
          x_ab[k] = xa[k] - L(p_.x[b0][k], p_.x[b1][k]);
          gradW[k] = F * x_ab[k];
        }
        L r2 = x_ab[0] * x_ab[0];
        for (int k = 1; k < Dim; ++k) r2 += x_ab[k] * x_ab[k];
        const L m_b(p_.mass[b0], p_.mass[b1]);
        L viscous = L::Zero();  // the Morris coefficient of u_ab (see force())
        if constexpr (Viscous)
          viscous = L(volume[b0], volume[b1]) * (eta_a + L(p_.eta[b0], p_.eta[b1])) * inv_rho_a * F * r2 / (r2 + eps);
        for (int i = 0; i < Dim; ++i) {
          // ((σ_a/ρ_a² + σ_b/ρ_b²)·∇_a W_ab)_i
          auto s_ab = [&](int k) -> L { return s_a(i, k) + L(s_rho2[b0](i, k), s_rho2[b1](i, k)); };
          L s_gradW = s_ab(0) * gradW[0];
          for (int k = 1; k < Dim; ++k) s_gradW += s_ab(k) * gradW[k];
          acc2[i] += m_b * s_gradW;
          if constexpr (Viscous) acc2[i] += viscous * (ua[i] - L(p_.u[b0][i], p_.u[b1][i]));
        }
      }
      for (int i = 0; i < Dim; ++i) acc[i] = acc2[i][0] + acc2[i][1];
    }
    for (; q < wall; ++q) {  // the last of an odd count (or all, with the artificial viscosity)
      const auto b = nbr_.j(q);
      acc += force(q, b, p_.eta[b]);
    }
    // Dummy neighbours carry the particle's own η.
    for (auto q = nbr_.wall_begin(a); q < nbr_.end(a); ++q) {
      const auto b = nbr_.j(q);
      V f = force(q, b, eta_a);
      if (condition_of(b) == BedCondition::friction) {
        // Coulomb bed: a bed contact can push but not pull (no adhesion); the particle's bed
        // forces are summed, then capped together below.
        const V& nb = p_.normal[b];
        const double f_n = f.dot(nb);
        if (f_n < 0.0) f -= f_n * nb;
        bed += f;
        bed_normal += std::max(f_n, 0.0) * nb;
      } else {
        acc += f;
      }
    }
    if (bed_normal.squaredNorm() > 0.0) {
      // The particle's grip on the bed is at most tan δ times its push on it. Capped per particle,
      // not per contact: the contacts' tangential parts from the pressure alone (the bed's lattice)
      // cancel in the sum, and capping them one by one would bias the grip.
      const V nrm = bed_normal.normalized();
      const double push = std::max(bed.dot(nrm), 0.0);
      const V tangential = bed - bed.dot(nrm) * nrm;
      const double limit = tan_bed_friction_ * push, t = tangential.norm();
      acc += push * nrm + (t > limit ? limit / t : 1.0) * tangential;
    }  // (no push, no grip)
    if (channel) {
      const double speed = ua.norm();
      if (speed > 0.0) acc -= std::min(wall_grip * std::abs(p_.sigma[a](2, 2)) * inv_rho_a, speed * inv_dt) / speed * ua;
    }
    p_.a[a] = acc + gravity_;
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
      const BedPoint b = bed_.template local<Dim>(x);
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
  const BedPoint b = finite ? bed_.template local<Dim>(x) : BedPoint{0.0, 0.0};
  if (!finite) {
    what = "a non-finite position or velocity";
    cause = "the run became unstable: a time step too large (lower numerics.cfl) or a spacing too coarse";
  } else if (const Surface* s = bed_.surface(); s && !(b.s >= d.smin && b.s <= d.smax && x[Dim - 1] >= d.zmin &&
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
