#include "solver/solver.hpp"

#include <algorithm>
#include <array>

#include <fmt/format.h>

#include "solver/pair_terms.hpp"
#include "solver/phase.hpp"

// The stress phase: the velocity gradient and the density of every material particle from its
// neighbours, then each particle's stress update by the material model on its own.
namespace gransph {

namespace {

// The velocity gradient's pair sums of row a two pairs at a time (lanes, pair_terms.hpp) up to pair
// `end`, with Continuity the continuity density's too (into drho); the lanes' partial sums added at
// the end into grad_u, A (and drho). Returns the first pair left (an odd one).
template <int Dim, bool Corrected, bool Continuity = false>
std::uint32_t two_lane_gradient(const Particles<Dim>& p, const NeighbourList<Dim>& nbr, const std::vector<double>& volume,
                                std::size_t a, const Vec<Dim>& xa, const Vec<Dim>& ua, Mat<Dim>& grad_u, Mat<Dim>& A,
                                std::uint32_t end, double* drho = nullptr, const pairs::DensityDiffusion* dd = nullptr) {
  using L = Eigen::Array2d;
  std::array<L, Dim * Dim> grad_u2, A2;  // column-major: (i, j) at i + Dim j
  grad_u2.fill(L::Zero());
  A2.fill(L::Zero());
  L drho2 = L::Zero();
  auto q = nbr.begin(a);
  for (; q + 1 < end; q += 2) {
    const pairs::Index<L> b{nbr.j(q), nbr.j(q + 1)};
    const auto nb = pairs::neighbour<L>(p, nbr, volume, {q, q + 1}, b, xa, ua);
    pairs::add_velocity_gradient<Dim, Corrected>(grad_u2.data(), A2.data(), nb);
    if constexpr (Continuity)
      pairs::add_continuity<Dim>(drho2, nb, p.rho[a], pairs::gather<L>(b, [&](auto j) { return p.rho[j]; }), *dd);
  }
  for (int k = 0; k < Dim * Dim; ++k) grad_u(k) = pairs::lane_sum(grad_u2[k]), A(k) = pairs::lane_sum(A2[k]);
  if constexpr (Continuity) *drho = pairs::lane_sum(drho2);
  return q;
}

// Free-surface summation density (as SPHinXsys): ρ = ρ_Σ + max(0, ρ_prev − ρ_Σ) ρ₀/ρ_prev takes the
// summation ρ_Σ = Σ_b m_b W_ab where the support is full and keeps ρ ≈ ρ₀ where it is cut by the
// free surface.
inline double free_surface_summation(double rho_sum, double rho_prev, double rho0) {
  return rho_sum + std::max(0.0, rho_prev - rho_sum) * rho0 / rho_prev;
}

// δ-SPH density diffusion δ h c_p ∇²(ρ − ρ_static) (Molteni & Colagrossi 2009, docs/method.md §6.1):
// the geostatic difference of the state pressure's density, ρ_c (1 + 2K₀)/3 ρ₀ g_n y_ab/K (the mean
// stress of σ_v = ρ₀ g depth with σ_h = σ_zz = K₀ σ_v), is removed, so the geostatic state is left
// alone. It varies with the depth normal to the bed (y of the computational frame) only: g_n = g_y.
pairs::DensityDiffusion density_diffusion(const Case& c, double h, double c_p, double rho0, double bulk_modulus,
                                          double g_normal, double eps) {
  const double static_drho = c.critical_density * rho0 * (1.0 + 2.0 * c.k0) / (3.0 * bulk_modulus);
  return {c.density_diffusion * h * c_p, static_drho * g_normal, eps};
}

// Kernel-gradient correction ∇u A⁻¹ (A's upper triangle summed): exact for a linear velocity field,
// applied where A is well conditioned (det A > 0.25; near-isolated particles keep the standard form).
template <int Dim>
void correct_gradient(Mat<Dim>& grad_u, Mat<Dim>& A) {
  A.template triangularView<Eigen::StrictlyLower>() = A.transpose();
  if (A.determinant() > 0.25) grad_u = grad_u * A.inverse();
}

}  // namespace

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
  const pairs::DensityDiffusion diffusion = density_diffusion(case_data_, h_, c_p_, rho0_, material.bulk_modulus(),
                                                              gravity_[1], eps),
                                no_diffusion{0.0, 0.0, eps};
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
    // One pair q: the velocity gradient's terms (pair_terms.hpp), then what only the scalar loop has:
    // the stress diffusion and the continuity density.
    auto pair = [&](std::uint32_t q, auto wall) {
      const std::uint32_t b = nbr_.j(q);
      const auto nb = pairs::neighbour<double>(p_, nbr_, volume, {q}, {b}, xa, ua);
      pairs::add_velocity_gradient<Dim, Corrected>(grad_u.data(), A.data(), nb);
      const V x_ab = xa - p_.x[b];
      const double F = nb.F;
      if constexpr (StressDiffusion) {
        const double V_b = nb.volume, r2 = x_ab.squaredNorm();
        // ∇²σ_a ≈ 2 Σ_b V_b (σ_a − σ_b − Δσ_static)(x_ab·∇W)/(r² + 0.01h²) on the dynamic part: the
        // hydrostatic difference Δσ_static = −ρ₀ (g·x_ab) I is removed, so a geostatic state is left
        // alone where the support is cut by the free surface.
        Tensor3 d = sigma_a - p_.sigma[b];
        d.diagonal().array() += rho0_ * gravity_.dot(x_ab);
        laplace_sigma += (2.0 * V_b * F * r2 / (r2 + eps)) * d;
      }
      // Continuity sees the wall's own velocity (at rest), not the mirrored dummy velocity
      // (Adami et al. 2012): a particle sliding along the bed neither compresses nor dilates.
      // (The simple-shear frame moves with the prescribed field: its velocity is its own.)
      if constexpr (!Summation) {
        if (!wall || moving_walls) pairs::add_continuity<Dim>(drho, nb, p_.rho[a], p_.rho[b], wall ? no_diffusion : diffusion);
        else drho -= p_.mass[b] * V(-ua).dot(F * x_ab);
      }
    };
    auto q = nbr_.begin(a);
    // The material pairs two at a time (with the summation density a wall pair is no different: the
    // whole row); the stress diffusion's sums stay in the scalar loop.
    if constexpr (Summation && !StressDiffusion)
      q = two_lane_gradient<Dim, Corrected>(p_, nbr_, volume, a, xa, ua, grad_u, A, nbr_.end(a));
    else if constexpr (!StressDiffusion)
      q = two_lane_gradient<Dim, Corrected, true>(p_, nbr_, volume, a, xa, ua, grad_u, A, nbr_.wall_begin(a), &drho,
                                                  &diffusion);
    for (; q < nbr_.wall_begin(a); ++q) pair(q, std::false_type{});  // the rest
    for (; q < nbr_.end(a); ++q) pair(q, std::true_type{});
    // (the summation density stored as a rate, so that the update below stays one formula)
    if constexpr (Summation) drho = (free_surface_summation(nbr_.mass_sum(a), p_.rho[a], rho0_) - p_.rho[a]) / dt;
    drho_dt_[a] = drho;
    if constexpr (Corrected) correct_gradient(grad_u, A);
    p_.velocity_gradient[a] = grad_u;  // (for the momentum's reconstructed artificial viscosity)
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
  forward(halo_.wall_velocity, Ghosts::boundary);  // from boundary_velocity (x, ρ, σ: as forwarded since they changed)
  Stopwatch sw{timers_.stress};
  const std::size_t n = p_.n_material;
  drho_dt_.resize(n);  // under MPI the local count changes at migrations
  const bool stress_diffusion = case_data_.stress_diffusion > 0.0;
  if (stress_diffusion) sigma_new_.resize(n);
  auto& sigma_new = sigma_new_;
  // V_b = m_b/ρ_b of every particle a neighbour reads (the material and the listed boundary rows).
  volume_.resize(p_.size());
  auto& volume = volume_;
  for_listed([&](std::size_t i) { volume[i] = p_.mass[i] / p_.rho[i]; });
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

template void Solver<2>::stress_update(double);
template void Solver<3>::stress_update(double);

}  // namespace gransph
