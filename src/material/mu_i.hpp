#pragma once
// The μ(I) elastic–viscoplastic material (docs/method.md §6.3): the local rheology of Jop, Forterre &
// Pouliquen (2006), μ(I) = μ_s + (μ₂ − μ_s)/(I₀/I + 1), I = γ̇ᵖ d/√(p/ρ_s), with the closed-form
// return of Dunatunga & Kamrin (2015). The pressure is the density state's (§6.1): σ = 0 below ρ_c;
// the deviator is Hooke's with the Jaumann rate, returned to τ = μ(I)p where the trial exceeds μ_s p.
// Isochoric: the plastic flow leaves the density, and so p, alone. No η∇²u: the rate term is the
// flow's own viscosity. Pure functions of one particle's state.
#include <algorithm>
#include <cmath>

#include "core/types.hpp"
#include "material/drucker_prager.hpp"  // StressUpdate, Substeps
#include "material/state_pressure.hpp"

namespace gransph {

struct Case;

struct MuI {
  static constexpr const char* name = "mu_i";
  static constexpr const char* default_pressure = "state";
  // The numerical dissipation alone: a weak artificial viscosity on all pairs (docs/method.md §6.3:
  // on approaching pairs only, it resists compression and not dilation, and the grain gas it leaves
  // runs the flow out).
  static constexpr const char* default_diffusion = "artificial_viscosity";
  static constexpr const char* default_av_pairs = "all";
  static constexpr double default_av_alpha = 0.02;

  double G = 0, K = 0;                 // shear and bulk moduli (I&G 6)
  double mu_s = 0, mu_2 = 0;           // static and limiting friction coefficients
  double I0 = 0, d = 0, rho_s = 0;     // inertial number scale, grain diameter [m], grain density [kg/m³]
  StatePressure state;

  static MuI from_parameters(double E, double nu, double friction_deg, double dynamic_friction_deg, double I0,
                             double grain_diameter, double grain_density, double critical_density);
  // From the case's [material] keys; errors name the keys.
  static MuI from_case(const Case& c);

  // μ(I) (M32)
  double friction(double I) const { return I > 0.0 ? mu_s + (mu_2 - mu_s) / (I0 / I + 1.0) : mu_s; }
  // The inertial number of a plastic shear rate at pressure p.
  double inertial_number(double plastic_shear_rate, double p) const {
    return p > 0.0 ? plastic_shear_rate * d / std::sqrt(p / rho_s) : 0.0;
  }
  // The τ of the return over Δt from a trial τ_tr > μ_s p (M35): the root of τ = μ(I) p with
  // γ̇ᵖ = (τ_tr − τ)/(GΔt), i.e. τ² − Bτ + H = 0, B = μ₂p + τ_tr + α, H = μ₂pτ_tr + μ_s pα,
  // α = G I₀ Δt √(p/ρ_s)/d; the smaller root, 2H/(B + √(B² − 4H)), with B² − 4H written as
  // (τ_tr − μ₂p + α)² + 4α(μ₂ − μ_s)p ≥ 0 (no cancellation). It lies in (μ_s p, min(τ_tr, μ₂p)).
  double shear_stress(double tau_trial, double p, double dt) const {
    const double alpha = G * I0 * dt * std::sqrt(p / rho_s) / d;
    const double B = mu_2 * p + tau_trial + alpha, H = mu_2 * p * tau_trial + mu_s * p * alpha;
    const double root = tau_trial - mu_2 * p + alpha;
    return 2.0 * H / (B + std::sqrt(root * root + 4.0 * alpha * (mu_2 - mu_s) * p));
  }

  // The material seam (material/material.hpp). `substeps` is not used: the return is closed-form.
  template <int Dim>
  StressUpdate update(const Tensor3& sigma, double rho, const Mat<Dim>& strain_rate, const Mat<Dim>& spin, double dt,
                      const Substeps& substeps, const Tensor3& extra_rate) const;
  double yield_stress(const Tensor3& sigma) const { return mu_s * std::max(-sigma.trace() / 3.0, 0.0); }
  void limit_wall_contact(Tensor3& sigma) const;  // no pull, at most μ₂ p
  double p_wave_speed(double density) const { return std::sqrt((K + 4.0 / 3.0 * G) / density); }
  double bulk_modulus() const { return K; }
  double shear_modulus() const { return G; }
  bool is_stress_free(const Tensor3&, double rho) const { return !state.connected(rho); }
  double initial_density(const Tensor3& sigma0, double) const { return state.density_of(-sigma0.trace() / 3.0); }
  double flowing_friction() const { return mu_s; }
};

}  // namespace gransph
