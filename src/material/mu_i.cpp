#include "material/mu_i.hpp"

#include <fmt/format.h>

#include "case/case.hpp"
#include "core/error.hpp"
#include "reference/analytic.hpp"

namespace gransph {

namespace {
constexpr double deg = reference::degree;
}

MuI MuI::from_parameters(double E, double nu, double friction_deg, double dynamic_friction_deg, double I0,
                         double grain_diameter, double grain_density, double critical_density) {
  MuI m;
  m.G = E / (2.0 * (1.0 + nu));
  m.K = E / (3.0 * (1.0 - 2.0 * nu));
  m.mu_s = std::tan(friction_deg * deg);
  m.mu_2 = std::tan(dynamic_friction_deg * deg);
  m.I0 = I0, m.d = grain_diameter, m.rho_s = grain_density;
  m.state = {m.K, critical_density};
  return m;
}

MuI MuI::from_case(const Case& c) {
  auto fail = [&](const char* key, const std::string& what) { throw CaseError(c.file, fmt::format("[material] {}", key), what); };
  if (!(c.dynamic_friction_angle > c.friction_angle))
    fail("dynamic_friction_angle", fmt::format("{} deg is not above friction_angle = {} deg; allowed: φ₂ > φ_s (μ(I) "
                                               "rises from tan φ_s to tan φ₂)", c.dynamic_friction_angle, c.friction_angle));
  if (c.critical_density > c.grain_density)
    fail("critical_density", fmt::format("{} kg/m^3 is above grain_density = {} kg/m^3: a solid fraction over 1; "
                                         "allowed: critical_density <= grain_density", c.critical_density, c.grain_density));
  if (c.pressure != "state")
    fail("pressure", "\"" + c.pressure + "\" with model = \"mu_i\": μ(I) takes its pressure from the density state; "
                     "allowed: \"state\"");
  if (c.cohesion > 0.0) fail("cohesion", fmt::format("{} Pa with model = \"mu_i\": the μ(I) law is cohesionless; allowed: 0", c.cohesion));
  if (c.dilatancy_angle > 0.0)
    fail("dilatancy_angle", fmt::format("{} deg with model = \"mu_i\": its flow is isochoric; allowed: 0", c.dilatancy_angle));
  return from_parameters(c.youngs_modulus, c.poisson_ratio, c.friction_angle, c.dynamic_friction_angle,
                         c.inertial_number_scale, c.grain_diameter, c.grain_density, c.critical_density);
}

template <int Dim>
StressUpdate MuI::update(const Tensor3& sigma, double rho, const Mat<Dim>& strain_rate, const Mat<Dim>& spin,
                         double dt, const Substeps&, const Tensor3& extra_rate) const {
  if (!state.connected(rho)) return {Tensor3::Zero(), 0.0, false, 0.0};  // a grain gas
  const double p = state.pressure(rho);
  const Tensor3 s = trial_deviator<Dim>(sigma, strain_rate, spin, G, dt, extra_rate);  // (M33)
  const double tau_trial = equivalent_shear_stress(s);
  StressUpdate out{s, 0.0, true, 0.0};
  if (tau_trial > mu_s * p) {
    const double tau = shear_stress(tau_trial, p, dt);
    out.sigma = (tau / tau_trial) * s;  // (M36)
    const double dgamma = (tau_trial - tau) / G;
    out.plastic_strain_increment = dgamma / std::sqrt(3.0), out.plastic_shear_rate = dgamma / dt, out.elastic = false;
  }
  out.sigma.diagonal().array() -= p;
  return out;
}

void MuI::limit_wall_contact(Tensor3& sigma) const {
  // The wall–material contact carries no tension (I₁ ≤ 0) and no more shear than the flow's limit μ₂ p.
  const double I1 = sigma.trace();
  if (I1 > 0.0) sigma.diagonal().array() -= I1 / 3.0;
  const double p = std::max(-sigma.trace() / 3.0, 0.0);
  Tensor3 s = sigma;
  s.diagonal().array() += p;
  const double tau = equivalent_shear_stress(s);
  if (tau > mu_2 * p) sigma = (mu_2 * p / tau) * s - p * Tensor3::Identity();
}

template StressUpdate MuI::update<2>(const Tensor3&, double, const Mat<2>&, const Mat<2>&, double, const Substeps&,
                                     const Tensor3&) const;
template StressUpdate MuI::update<3>(const Tensor3&, double, const Mat<3>&, const Mat<3>&, double, const Substeps&,
                                     const Tensor3&) const;

}  // namespace gransph
