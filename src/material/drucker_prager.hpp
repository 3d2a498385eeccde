#pragma once
// Elastic–perfectly plastic Drucker–Prager material (docs/method.md §1; Bui et al. 2008; I&G 3–11),
// the paper's model, with the pressure of its rate form (I&G 3) or from the density state (§6.1).
// Pure functions of one particle's state: tension positive, full 3×3 stress (plane strain keeps
// σ_zz). Nothing here knows about particles or neighbours.
#include <cmath>

#include "core/types.hpp"
#include "material/state_pressure.hpp"

namespace gransph {

struct Case;

struct DruckerPrager {
  static constexpr const char* name = "drucker_prager";
  // The defaults of a case that names this model (the paper's: the rate pressure, the I&G η).
  static constexpr const char* default_pressure = "rate";
  static constexpr const char* default_diffusion = "dp";
  static constexpr const char* default_av_pairs = "approaching";  // Monaghan's, as an option
  static constexpr double default_av_alpha = 0.1;
  double youngs_modulus, poisson_ratio;
  double lambda_e, G, K;      // Lamé constants and bulk modulus (I&G 6)
  double alpha_phi, alpha_psi;  // yield and potential slopes (I&G 10, 11)
  double kappa;               // cohesion term 3c/√(9 + 12 tan²φ)
  double sin_phi;
  // material.pressure = "state": p from the density (§6.1), the deviator returned to the cone at
  // that p (ψ = 0); else the rate form of I&G 3 with the tension cut-off.
  bool state_pressure = false;
  StatePressure state;

  static DruckerPrager from_parameters(double E, double nu, double friction_deg,
                                       double dilatancy_deg, double cohesion);
  // From the case's [material] keys (material.dp_fit, material.pressure); errors name the keys.
  static DruckerPrager from_case(const Case& c);

  // The material seam (material/material.hpp), defined below. ε̇ and ω of the dimension: in 2D the
  // in-plane tensors (plane strain: their z components are zero); ρ the density at the step's end.
  // Over Δt, in sub-steps where it yields (integrate_stress below), or with the state pressure.
  template <int Dim>
  struct StressUpdate update(const Tensor3& sigma, double rho, const Mat<Dim>& strain_rate, const Mat<Dim>& spin,
                             double dt, const struct Substeps& substeps, const Tensor3& extra_rate) const;
  double yield_stress(const Tensor3& sigma) const;  // κ + α_φ p_I, p_I = max(−I₁, 0) (I&G 15)
  void limit_wall_contact(Tensor3& sigma) const;    // tension cut at I₁ = 0, then the cone
  double p_wave_speed(double density) const { return std::sqrt((K + 4.0 / 3.0 * G) / density); }
  double bulk_modulus() const { return K; }
  double shear_modulus() const { return G; }
  // Carries no stress: below ρ_c with the state pressure; else at the cone's apex I₁ = κ/α_φ (where
  // the tension cut-off leaves a particle) within 1e-9 K (diagnostics/diagnostics.hpp says why).
  bool is_stress_free(const Tensor3& sigma, double rho) const {
    return state_pressure ? !state.connected(rho) : at_apex(sigma, 1e-9 * K);
  }
  bool at_apex(const Tensor3& sigma, double tolerance) const { return sigma.trace() >= kappa / alpha_phi - tolerance; }
  // The density of a particle that starts at σ⁰: the state's ρ_c(1 + p₀/K), else ρ₀.
  double initial_density(const Tensor3& sigma0, double rho0) const {
    return state_pressure ? state.density_of(-sigma0.trace() / 3.0) : rho0;
  }
  // τ/p of steady simple shear with ψ = 0, c = 0: 3α_φ (Davis 1968: ≈ sin φ for the plane-strain fit).
  double flowing_friction() const { return 3.0 * alpha_phi; }
};

double alpha_of_angle(double angle_deg);  // tan a / √(9 + 12 tan² a): reference::drucker_prager_alpha

struct Invariants {
  double I1;    // tr σ
  Tensor3 s;    // deviator
  double J2;    // ½ s:s
};
Invariants invariants(const Tensor3& sigma);

// f = √J₂ + α_φ I₁ − κ  (I&G 10)
double yield_function(const DruckerPrager& m, const Tensor3& sigma);

struct StressUpdate {
  Tensor3 sigma;
  double plastic_strain_increment;  // Δε̄_p = √(⅔ Δe_p:Δe_p), multiplier and corrections
  bool elastic = false;             // no plastic multiplier, no tension cut, no return: Hooke alone
  double plastic_shear_rate = 0.0;  // γ̇ᵖ = √3 Δε̄_p/Δt, the equivalent plastic shear rate [1/s]
};

// One explicit step of the Jaumann stress rate with the plastic multiplier (I&G 3, 9), followed by
// the tension-cracking and return-to-yield-surface corrections of Bui et al. (2008).
// `extra_rate` is a stress rate added to the elastic trial (e.g. the stress diffusion), before the
// corrections. ε̇ and ω are Dim×Dim: in 2D (plane strain, σ_xz = σ_yz = 0) the Jaumann terms and
// 2μ_e ε̇ act on the in-plane block only, σ_zz through the λ_e tr ε̇ and plastic terms; no 3×3 products.
template <int Dim>
StressUpdate update_stress(const DruckerPrager& m, const Tensor3& sigma, const Mat<Dim>& strain_rate,
                           const Mat<Dim>& spin, double dt, const Tensor3& extra_rate = Tensor3::Zero());

// How a step's stress is integrated where it yields (numerics.substep_increment, max_substeps; their
// defaults are the case schema's).
struct Substeps {
  double increment;  // Λ_max: the largest elastic increment 2GΔt|ė| of a sub-step over the cone's radius
  int max;           // at most this many sub-steps; 1: one explicit update per step (Bui et al. 2008)
};

// The sub-steps a yielding step takes: ⌈Λ/Λ_max⌉ (at most `max`), Λ = 2GΔt|ė|/R, ė the deviatoric
// strain rate (its zz part −tr ε̇/3 too in plane strain), R = κ − α_φ I₁ the cone's radius, the
// larger of the step's start and of its elastic end I₁ + 3KΔt tr ε̇; 1 where R ≤ 0 throughout (the
// tension cut-off decides).
template <int Dim>
int substep_count(const DruckerPrager& m, const Tensor3& sigma, const Mat<Dim>& strain_rate, double dt,
                  const Substeps& s);

// One step of I&G 3 with ε̇ and ω held over Δt: update_stress, or, where that update yields,
// substep_count equal sub-steps of it. One explicit update loses the stress's direction once
// Λ > 1 (in a flow Λ ≈ 5 at C_cfl = 0.2), and the flowing strength then falls with Δt, E and Δx;
// in sub-steps of Λ ≤ Λ_max it does not (cases/README.md, "Stress sub-steps"). An update that stays
// elastic is kept as it is: its straight path in stress space starts and ends inside the convex
// cone, so sub-steps would only refine the Jaumann rotation.
template <int Dim>
StressUpdate integrate_stress(const DruckerPrager& m, const Tensor3& sigma, const Mat<Dim>& strain_rate,
                              const Mat<Dim>& spin, double dt, const Substeps& substeps,
                              const Tensor3& extra_rate = Tensor3::Zero());

// Plastic multiplier λ̇ (I&G 9): zero when elastic or unloading.
template <int Dim>
double plastic_multiplier(const DruckerPrager& m, const Tensor3& sigma, const Mat<Dim>& strain_rate);

// Corrections; each returns the Δε̄_p it implies.
double tension_crack(const DruckerPrager& m, Tensor3& sigma);
double return_to_yield(const DruckerPrager& m, Tensor3& sigma);

}  // namespace gransph
