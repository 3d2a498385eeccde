#include "material/drucker_prager.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "case/case.hpp"
#include "core/error.hpp"
#include "reference/analytic.hpp"

namespace gransph {

namespace {
constexpr double deg = reference::degree;
}

// The one definition of α is the reference one (the tests and the report use it too).
double alpha_of_angle(double angle_deg) { return reference::drucker_prager_alpha(angle_deg); }

DruckerPrager DruckerPrager::from_parameters(double E, double nu, double friction_deg,
                                             double dilatancy_deg, double cohesion) {
  DruckerPrager m{};
  m.youngs_modulus = E;
  m.poisson_ratio = nu;
  m.lambda_e = E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
  m.G = E / (2.0 * (1.0 + nu));
  m.K = m.lambda_e + 2.0 / 3.0 * m.G;
  m.alpha_phi = alpha_of_angle(friction_deg);
  m.alpha_psi = alpha_of_angle(dilatancy_deg);
  m.kappa = reference::drucker_prager_kappa(cohesion, friction_deg);
  m.sin_phi = std::sin(friction_deg * deg);
  return m;
}

DruckerPrager DruckerPrager::from_case(const Case& c) {
  DruckerPrager m = from_parameters(c.youngs_modulus, c.poisson_ratio, c.friction_angle, c.dilatancy_angle, c.cohesion);
  if (c.dp_fit == "simple_shear") {
    // α = tan a/3 and κ = c: steady simple shear (ψ = 0) then carries τ = c + p tan φ (§6.2).
    m.alpha_phi = std::tan(c.friction_angle * deg) / 3.0;
    m.alpha_psi = std::tan(c.dilatancy_angle * deg) / 3.0;
    m.kappa = c.cohesion;
  }
  if (c.pressure == "state") {
    if (c.dilatancy_angle > 0.0)
      throw CaseError(c.file, "[material] dilatancy_angle",
                      fmt::format("{} deg with material.pressure = \"state\": a dilatant flow would move the critical "
                                  "density, which this model keeps fixed; allowed: 0, or material.pressure = \"rate\"",
                                  c.dilatancy_angle));
    m.state_pressure = true;
    m.state = {m.K, c.critical_density};
  }
  return m;
}

Invariants invariants(const Tensor3& sigma) {
  Invariants v;
  v.I1 = sigma.trace();
  v.s = sigma - (v.I1 / 3.0) * Tensor3::Identity();
  v.J2 = 0.5 * v.s.squaredNorm();
  return v;
}

double yield_function(const DruckerPrager& m, const Tensor3& sigma) {
  const Invariants v = invariants(sigma);
  return std::sqrt(v.J2) + m.alpha_phi * v.I1 - m.kappa;
}

namespace {
// λ̇ of I&G 9 from the invariants v of σ (made once per update).
template <int Dim>
double plastic_multiplier_of(const DruckerPrager& m, const Invariants& v, const Mat<Dim>& strain_rate) {
  const double sqrtJ2 = std::sqrt(v.J2);
  const double scale = m.kappa - m.alpha_phi * v.I1;  // √J₂ on the cone
  if (sqrtJ2 <= 1e-12 * std::abs(scale) || scale <= 0.0) return 0.0;
  const double f = sqrtJ2 + m.alpha_phi * v.I1 - m.kappa;
  if (f < -1e-9 * scale) return 0.0;  // inside the cone: elastic
  // s:ε̇ over the dimension's components (ε̇'s others are zero)
  const double s_rate = v.s.template topLeftCorner<Dim, Dim>().cwiseProduct(strain_rate).sum();
  const double numerator = 3.0 * m.K * m.alpha_phi * strain_rate.trace() + (m.G / sqrtJ2) * s_rate;
  const double denominator = 9.0 * m.K * m.alpha_phi * m.alpha_psi + m.G;
  const double lambda_dot = numerator / denominator;  // (I&G 9)
  return lambda_dot > 0.0 ? lambda_dot : 0.0;        // unloading is elastic
}
}  // namespace

template <int Dim>
double plastic_multiplier(const DruckerPrager& m, const Tensor3& sigma, const Mat<Dim>& strain_rate) {
  return plastic_multiplier_of<Dim>(m, invariants(sigma), strain_rate);
}

namespace {
// Past the apex I₁ = κ/α_φ of a cone: shift the normal stresses back to it (shear unchanged).
// Returns whether it cut.
bool cut_at_apex(double alpha_phi, double kappa, Tensor3& sigma) {
  const double I1 = sigma.trace();
  if (alpha_phi > 0.0 && -alpha_phi * I1 + kappa < 0.0) {
    const double shift = (I1 - kappa / alpha_phi) / 3.0;
    sigma.diagonal().array() -= shift;
    return true;
  }
  return false;
}
}  // namespace

double tension_crack(const DruckerPrager& m, Tensor3& sigma) {
  cut_at_apex(m.alpha_phi, m.kappa, sigma);
  return 0.0;  // purely volumetric: no equivalent (deviatoric) plastic strain
}

double return_to_yield(const DruckerPrager& m, Tensor3& sigma) {
  const Invariants v = invariants(sigma);
  const double sqrtJ2 = std::sqrt(v.J2);
  const double limit = -m.alpha_phi * v.I1 + m.kappa;
  if (sqrtJ2 <= limit) return 0.0;
  const double r = limit > 0.0 ? limit / sqrtJ2 : 0.0;
  sigma = r * v.s + (v.I1 / 3.0) * Tensor3::Identity();
  // Deviatoric plastic strain Δe_p = (1 − r) s / (2G); √(⅔ Δe_p:Δe_p) = (1 − r)√J₂ /(√3 G)
  return (1.0 - r) * sqrtJ2 / (std::sqrt(3.0) * m.G);
}

namespace {
// The update of I&G 3 on two representations of σ: the full 3×3 tensor (3D), and in plane strain
// (2D) its four components xx, yy, xy, zz — σ_xz = σ_yz = 0 stay zero, as ε̇ and ω have no z
// parts — with the same formulas written out (no 3×3 products: a sub-stepped 2D update costs a
// third). tests/unit/test_drucker_prager.cpp holds the two to each other.
struct PlaneStress {
  double xx, yy, xy, zz;
  double trace() const { return xx + yy + zz; }
};
PlaneStress plane(const Tensor3& t) { return {t(0, 0), t(1, 1), t(0, 1), t(2, 2)}; }
Tensor3 full(const PlaneStress& p) {
  Tensor3 t = Tensor3::Zero();
  t(0, 0) = p.xx, t(1, 1) = p.yy, t(2, 2) = p.zz, t(0, 1) = t(1, 0) = p.xy;
  return t;
}

// The stress rate at σ: the elastic trial with the Jaumann terms, less λ̇ (I&G 9) times the plastic
// part; a sub-step and its whole step share the one at their common start.
template <class S>
struct StressRate {
  S rate;
  double lambda_dot;
};

template <int Dim>
StressRate<Tensor3> stress_rate(const DruckerPrager& m, const Tensor3& sigma, const Mat<Dim>& strain_rate,
                                const Mat<Dim>& spin, const Tensor3& extra_rate) {
  // Elastic trial rate with the Jaumann terms (I&G 3): ωσ − σω and 2μ_e ε̇ on the dimension's block
  // (plane strain: ω, ε̇ and σ's out-of-plane shear are zero, so the rest of ωσ − σω is).
  const Mat<Dim> sigma_d = sigma.template topLeftCorner<Dim, Dim>();
  StressRate<Tensor3> r{embed<Dim>(Mat<Dim>(spin * sigma_d - sigma_d * spin)), 0.0};
  r.rate.diagonal().array() += m.lambda_e * strain_rate.trace();
  r.rate.template topLeftCorner<Dim, Dim>() += 2.0 * m.G * strain_rate;
  r.rate += extra_rate;
  const Invariants v = invariants(sigma);
  r.lambda_dot = plastic_multiplier_of<Dim>(m, v, strain_rate);
  if (r.lambda_dot > 0.0) {
    // λ_e tr(∂g/∂σ) I + 2μ_e ∂g/∂σ = 3K α_ψ I + (G/√J₂) s
    r.rate -= r.lambda_dot * (3.0 * m.K * m.alpha_psi * Tensor3::Identity() + (m.G / std::sqrt(v.J2)) * v.s);
  }
  return r;
}

// The same in plane strain, ω = [[0, w], [−w, 0]], on what the step holds fixed (PlaneStep) and
// with √J₂ of s given: a sub-step carries it from the one before (see advance below), so no
// square root is taken here.
struct PlaneStep {
  double w, e_xx, e_yy, e_xy;
  PlaneStress elastic;  // λ_e tr ε̇ I + 2G ε̇ + the extra rate
  double volumetric_numerator, inv_denominator;  // 3Kα_φ tr ε̇ and 1/(9Kα_φα_ψ + G) (I&G 9)
  double inv_sqrt3, inv_sqrt3_G;                 // 1/√3 and 1/(√3 G), for the plastic strain
};
PlaneStep plane_step(const DruckerPrager& m, const Mat<2>& strain_rate, const Mat<2>& spin, const PlaneStress& extra) {
  const double e_xx = strain_rate(0, 0), e_yy = strain_rate(1, 1), e_xy = strain_rate(0, 1);
  const double volumetric = m.lambda_e * (e_xx + e_yy), two_G = 2.0 * m.G;
  return {spin(0, 1), e_xx, e_yy, e_xy,
          {volumetric + two_G * e_xx + extra.xx, volumetric + two_G * e_yy + extra.yy, two_G * e_xy + extra.xy,
           volumetric + extra.zz},
          3.0 * m.K * m.alpha_phi * (e_xx + e_yy), 1.0 / (9.0 * m.K * m.alpha_phi * m.alpha_psi + m.G),
          1.0 / std::sqrt(3.0), 1.0 / (std::sqrt(3.0) * m.G)};
}
double sqrt_J2(const PlaneStress& s) {
  const double mean = s.trace() / 3.0, s_xx = s.xx - mean, s_yy = s.yy - mean, s_zz = s.zz - mean;
  return std::sqrt(0.5 * (s_xx * s_xx + s_yy * s_yy + s_zz * s_zz) + s.xy * s.xy);
}
StressRate<PlaneStress> stress_rate(const DruckerPrager& m, const PlaneStep& k, const PlaneStress& s, double sqrtJ2) {
  const double w = k.w;
  StressRate<PlaneStress> r{{2.0 * w * s.xy + k.elastic.xx,    // (ωσ − σω)_xx = 2w σ_xy
                             -2.0 * w * s.xy + k.elastic.yy,   // (ωσ − σω)_yy = −2w σ_xy
                             w * (s.yy - s.xx) + k.elastic.xy,  // (ωσ − σω)_xy
                             k.elastic.zz},
                            0.0};
  // λ̇ of I&G 9 (as plastic_multiplier_of)
  const double I1 = s.trace(), mean = I1 / 3.0;
  const double scale = m.kappa - m.alpha_phi * I1;
  if (sqrtJ2 <= 1e-12 * std::abs(scale) || scale <= 0.0) return r;
  if (sqrtJ2 + m.alpha_phi * I1 - m.kappa < -1e-9 * scale) return r;  // inside the cone: elastic
  const double s_xx = s.xx - mean, s_yy = s.yy - mean, s_zz = s.zz - mean;
  const double s_rate = s_xx * k.e_xx + s_yy * k.e_yy + 2.0 * s.xy * k.e_xy;  // s:ε̇
  const double G_sqrtJ2 = m.G / sqrtJ2;
  const double lambda_dot = (k.volumetric_numerator + G_sqrtJ2 * s_rate) * k.inv_denominator;
  if (!(lambda_dot > 0.0)) return r;  // unloading is elastic
  r.lambda_dot = lambda_dot;
  const double volumetric_p = lambda_dot * 3.0 * m.K * m.alpha_psi, deviatoric_p = lambda_dot * G_sqrtJ2;
  r.rate.xx -= volumetric_p + deviatoric_p * s_xx;
  r.rate.yy -= volumetric_p + deviatoric_p * s_yy;
  r.rate.zz -= volumetric_p + deviatoric_p * s_zz;
  r.rate.xy -= deviatoric_p * s.xy;
  return r;
}

// The corrections of Bui et al. (2008) in plane strain (as cut_at_apex and return_to_yield).
bool cut_at_apex(double alpha_phi, double kappa, PlaneStress& s) {
  const double I1 = s.trace();
  if (!(alpha_phi > 0.0 && -alpha_phi * I1 + kappa < 0.0)) return false;
  const double shift = (I1 - kappa / alpha_phi) / 3.0;
  s.xx -= shift, s.yy -= shift, s.zz -= shift;
  return true;
}
// Also gives √J₂ of the result: the cone's radius where it returned (r√J₂ of the trial), the
// trial's own where it did not.
double return_to_yield(const DruckerPrager& m, const PlaneStep& k, PlaneStress& s, double& sqrtJ2_after) {
  const double I1 = s.trace(), mean = I1 / 3.0;
  const double s_xx = s.xx - mean, s_yy = s.yy - mean, s_zz = s.zz - mean;
  const double sqrtJ2 = std::sqrt(0.5 * (s_xx * s_xx + s_yy * s_yy + s_zz * s_zz) + s.xy * s.xy);
  const double limit = -m.alpha_phi * I1 + m.kappa;
  sqrtJ2_after = sqrtJ2;
  if (sqrtJ2 <= limit) return 0.0;
  const double r = limit > 0.0 ? limit / sqrtJ2 : 0.0;
  s = {r * s_xx + mean, r * s_yy + mean, r * s.xy, r * s_zz + mean};
  sqrtJ2_after = limit > 0.0 ? limit : 0.0;
  return (1.0 - r) * sqrtJ2 * k.inv_sqrt3_G;
}

PlaneStress operator+(const PlaneStress& a, const PlaneStress& b) { return {a.xx + b.xx, a.yy + b.yy, a.xy + b.xy, a.zz + b.zz}; }
PlaneStress operator*(double k, const PlaneStress& a) { return {k * a.xx, k * a.yy, k * a.xy, k * a.zz}; }

// σ + Δt σ̇, then the corrections of Bui et al. (2008), on either representation.
template <class S>
struct Advanced {
  S sigma;
  double plastic_strain_increment;
  bool elastic;
};
template <class S>
Advanced<S> advance(const DruckerPrager& m, const S& sigma, const StressRate<S>& r, double dt) {
  // ė_p = λ̇ s/(2√J₂): √(⅔ ė_p:ė_p) = λ̇/√3
  Advanced<S> out{sigma + dt * r.rate, r.lambda_dot > 0.0 ? r.lambda_dot * dt / std::sqrt(3.0) : 0.0, false};
  const bool cut = cut_at_apex(m.alpha_phi, m.kappa, out.sigma);  // tension cracking: Δε̄_p = 0
  const double returned = return_to_yield(m, out.sigma);
  out.plastic_strain_increment += returned;
  out.elastic = !(r.lambda_dot > 0.0) && !cut && !(returned > 0.0);
  return out;
}

// The plane-strain advance carries √J₂ of the stress from one sub-step to the next (the return
// computes it anyway), so that a sub-step takes one square root where the general form takes two:
// the sub-steps run one after another, and the square roots and divisions are most of the time
// each one waits for.
struct PlaneAdvanced : Advanced<PlaneStress> {
  double sqrtJ2;  // of sigma
};
PlaneAdvanced advance(const DruckerPrager& m, const PlaneStep& k, const PlaneStress& sigma,
                      const StressRate<PlaneStress>& r, double dt) {
  PlaneAdvanced out{{sigma + dt * r.rate, r.lambda_dot > 0.0 ? r.lambda_dot * dt * k.inv_sqrt3 : 0.0, false}, 0.0};
  const bool cut = cut_at_apex(m.alpha_phi, m.kappa, out.sigma);  // tension cracking: Δε̄_p = 0
  const double returned = return_to_yield(m, k, out.sigma, out.sqrtJ2);
  out.plastic_strain_increment += returned;
  out.elastic = !(r.lambda_dot > 0.0) && !cut && !(returned > 0.0);
  return out;
}

// The whole step from `from` (an Advanced of σ⁰ with no strain), or where it yields count()
// sub-steps, the first with the whole step's rate; rate_of(a) and advance_by(a, rate, dt) on
// either representation.
template <class A, class RateOf, class AdvanceBy, class Count>
A integrate(const A& from, RateOf&& rate_of, AdvanceBy&& advance_by, Count&& count, double dt) {
  const auto start = rate_of(from);
  const A whole = advance_by(from, start, dt);
  if (whole.elastic) return whole;
  const int n = count();
  if (n <= 1) return whole;
  A out = advance_by(from, start, dt / n);
  for (int k = 1; k < n; ++k) {
    const double strain = out.plastic_strain_increment;
    out = advance_by(out, rate_of(out), dt / n);
    out.plastic_strain_increment += strain;
  }
  out.elastic = false;
  return out;
}

// integrate on the dimension's representation, with substep_count where it yields (`substeps`
// null: one explicit update).
template <int Dim>
StressUpdate integrate_on(const DruckerPrager& m, const Tensor3& sigma, const Mat<Dim>& strain_rate,
                          const Mat<Dim>& spin, double dt, const Substeps* substeps, const Tensor3& extra_rate) {
  auto count = [&] { return substeps ? substep_count<Dim>(m, sigma, strain_rate, dt, *substeps) : 1; };
  if constexpr (Dim == 2) {
    const PlaneStep k = plane_step(m, strain_rate, spin, plane(extra_rate));
    const PlaneStress sigma0 = plane(sigma);
    const PlaneAdvanced a = integrate(
        PlaneAdvanced{{sigma0, 0.0, true}, sqrt_J2(sigma0)},
        [&](const PlaneAdvanced& x) { return stress_rate(m, k, x.sigma, x.sqrtJ2); },
        [&](const PlaneAdvanced& x, const StressRate<PlaneStress>& r, double h) { return advance(m, k, x.sigma, r, h); },
        count, dt);
    return {full(a.sigma), a.plastic_strain_increment, a.elastic};
  } else {
    const auto a = integrate(
        Advanced<Tensor3>{sigma, 0.0, true},
        [&](const Advanced<Tensor3>& x) { return stress_rate<Dim>(m, x.sigma, strain_rate, spin, extra_rate); },
        [&](const Advanced<Tensor3>& x, const StressRate<Tensor3>& r, double h) { return advance(m, x.sigma, r, h); },
        count, dt);
    return {a.sigma, a.plastic_strain_increment, a.elastic};
  }
}
}  // namespace

template <int Dim>
StressUpdate update_stress(const DruckerPrager& m, const Tensor3& sigma, const Mat<Dim>& strain_rate,
                           const Mat<Dim>& spin, double dt, const Tensor3& extra_rate) {
  return integrate_on<Dim>(m, sigma, strain_rate, spin, dt, nullptr, extra_rate);
}

template <int Dim>
int substep_count(const DruckerPrager& m, const Tensor3& sigma, const Mat<Dim>& strain_rate, double dt,
                  const Substeps& s) {
  const double I1 = sigma.trace(), tr = strain_rate.trace();
  const double radius = std::max(m.kappa - m.alpha_phi * I1, m.kappa - m.alpha_phi * (I1 + 3.0 * m.K * dt * tr));
  if (!(radius > 0.0) || s.max <= 1) return 1;
  Mat<Dim> e = strain_rate;
  e.diagonal().array() -= tr / 3.0;
  const double e_zz = Dim == 2 ? -tr / 3.0 : 0.0;
  const double increment = 2.0 * m.G * dt * std::sqrt(0.5 * (e.squaredNorm() + e_zz * e_zz)) / radius;  // Λ
  return static_cast<int>(std::clamp(std::ceil(increment / s.increment), 1.0, static_cast<double>(s.max)));
}

template <int Dim>
StressUpdate integrate_stress(const DruckerPrager& m, const Tensor3& sigma, const Mat<Dim>& strain_rate,
                              const Mat<Dim>& spin, double dt, const Substeps& substeps, const Tensor3& extra_rate) {
  return integrate_on<Dim>(m, sigma, strain_rate, spin, dt, &substeps, extra_rate);
}

namespace {
// The state pressure's update (§6.1): σ = 0 below ρ_c; else the Jaumann–Hooke trial deviator,
// returned radially to the cone's radius κ + 3α_φ p at the state's p (with ψ = 0 the plastic flow
// is deviatoric and p is the density's, so the return at fixed p is the exact one).
template <int Dim>
StressUpdate update_at_state_pressure(const DruckerPrager& m, const Tensor3& sigma, double rho,
                                      const Mat<Dim>& strain_rate, const Mat<Dim>& spin, double dt,
                                      const Tensor3& extra_rate) {
  if (!m.state.connected(rho)) return {Tensor3::Zero(), 0.0, false, 0.0};
  const double p = m.state.pressure(rho);
  Tensor3 s = trial_deviator<Dim>(sigma, strain_rate, spin, m.G, dt, extra_rate);
  const double tau_trial = equivalent_shear_stress(s), tau_yield = m.kappa + 3.0 * m.alpha_phi * p;
  StressUpdate out{s, 0.0, true, 0.0};
  if (tau_trial > tau_yield) {
    out.sigma = (tau_yield / tau_trial) * s;
    const double dgamma = (tau_trial - tau_yield) / m.G;  // Δγᵖ: the shear the return removed
    out.plastic_strain_increment = dgamma / std::sqrt(3.0), out.plastic_shear_rate = dgamma / dt;
    out.elastic = false;
  }
  out.sigma.diagonal().array() -= p;
  return out;
}
}  // namespace

template <int Dim>
StressUpdate DruckerPrager::update(const Tensor3& sigma, double rho, const Mat<Dim>& strain_rate, const Mat<Dim>& spin,
                                   double dt, const Substeps& substeps, const Tensor3& extra_rate) const {
  if (state_pressure) return update_at_state_pressure<Dim>(*this, sigma, rho, strain_rate, spin, dt, extra_rate);
  StressUpdate out = integrate_stress<Dim>(*this, sigma, strain_rate, spin, dt, substeps, extra_rate);
  out.plastic_shear_rate = std::sqrt(3.0) * out.plastic_strain_increment / dt;
  return out;
}

template StressUpdate update_stress<2>(const DruckerPrager&, const Tensor3&, const Mat<2>&, const Mat<2>&, double,
                                       const Tensor3&);
template StressUpdate update_stress<3>(const DruckerPrager&, const Tensor3&, const Mat<3>&, const Mat<3>&, double,
                                       const Tensor3&);
template double plastic_multiplier<2>(const DruckerPrager&, const Tensor3&, const Mat<2>&);
template double plastic_multiplier<3>(const DruckerPrager&, const Tensor3&, const Mat<3>&);
template int substep_count<2>(const DruckerPrager&, const Tensor3&, const Mat<2>&, double, const Substeps&);
template int substep_count<3>(const DruckerPrager&, const Tensor3&, const Mat<3>&, double, const Substeps&);
template StressUpdate integrate_stress<2>(const DruckerPrager&, const Tensor3&, const Mat<2>&, const Mat<2>&, double,
                                          const Substeps&, const Tensor3&);
template StressUpdate integrate_stress<3>(const DruckerPrager&, const Tensor3&, const Mat<3>&, const Mat<3>&, double,
                                          const Substeps&, const Tensor3&);
template StressUpdate DruckerPrager::update<2>(const Tensor3&, double, const Mat<2>&, const Mat<2>&, double,
                                               const Substeps&, const Tensor3&) const;
template StressUpdate DruckerPrager::update<3>(const Tensor3&, double, const Mat<3>&, const Mat<3>&, double,
                                               const Substeps&, const Tensor3&) const;

double DruckerPrager::yield_stress(const Tensor3& sigma) const {
  const double p_I = std::max(-sigma.trace(), 0.0);  // p_I = −I₁ (compression)
  return kappa + alpha_phi * p_I;
}

void DruckerPrager::limit_wall_contact(Tensor3& sigma) const {
  // The wall–material contact has no adhesion in tension even for a cohesive material: its normal
  // stresses are cut at I₁ = 0 (the cohesionless apex), its shear at the material's cone.
  cut_at_apex(alpha_phi, 0.0, sigma);
  return_to_yield(*this, sigma);
}

}  // namespace gransph
