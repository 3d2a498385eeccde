// The μ(I) material (docs/method.md §6.3): its closed-form return against a bisection solve of
// τ = μ(I) p, and the update's regimes (elastic, flowing, disconnected), on single states.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "case/case.hpp"
#include "core/error.hpp"
#include "material/material.hpp"
#include "material/mu_i.hpp"

using namespace gransph;

namespace {
MuI glass_beads(double E = 1e6) {  // Jop, Forterre & Pouliquen (2005)
  return MuI::from_parameters(E, 0.3, 20.9, 32.76, 0.279, 5e-4, 2450.0, 1500.0);
}

// τ = μ(I(τ)) p with I = (τ_tr − τ) d/(GΔt √(p/ρ_s)), by bisection on (μ_s p, min(τ_tr, μ₂ p)).
double bisection(const MuI& m, double tau_trial, double p, double dt) {
  auto residual = [&](double tau) {
    const double I = m.inertial_number((tau_trial - tau) / (m.G * dt), p);
    return tau - m.friction(I) * p;
  };
  double lo = m.mu_s * p, hi = std::min(tau_trial, m.mu_2 * p);
  for (int k = 0; k < 200 && hi - lo > 0.0; ++k) {
    const double mid = 0.5 * (lo + hi);
    (residual(mid) < 0.0 ? lo : hi) = mid;
    if (mid == lo && mid == hi) break;
  }
  return 0.5 * (lo + hi);
}
}  // namespace

TEST_CASE("mu(I): the closed-form return is the root of tau = mu(I) p (10 000 random states)", "[material][mu_i]") {
  std::mt19937_64 rng(20261218);
  auto uniform_log = [&](double a, double b) { return std::exp(std::uniform_real_distribution<double>(std::log(a), std::log(b))(rng)); };
  double worst = 0.0;
  for (int k = 0; k < 10000; ++k) {
    const MuI m = glass_beads(uniform_log(1e5, 1e9));
    const double p = uniform_log(1.0, 1e6), dt = uniform_log(1e-7, 1e-3);
    const double tau_trial = m.mu_s * p * (1.0 + uniform_log(1e-6, 1e2));
    const double tau = m.shear_stress(tau_trial, p, dt);
    const double exact = bisection(m, tau_trial, p, dt);
    INFO("p " << p << " tau_trial " << tau_trial << " dt " << dt << " G " << m.G);
    REQUIRE(tau > m.mu_s * p);
    REQUIRE(tau < std::min(tau_trial, m.mu_2 * p));
    worst = std::max(worst, std::abs(tau - exact) / exact);
  }
  INFO("largest relative difference " << worst);
  CHECK(worst < 1e-12);
}

TEST_CASE("mu(I): elastic below mu_s p, on mu(I) above it, isochoric, a grain gas below rho_c", "[material][mu_i]") {
  const MuI m = glass_beads();
  const double rho = m.state.density_of(1000.0), p = m.state.pressure(rho), dt = 1e-5;
  REQUIRE(p == Approx(1000.0).epsilon(1e-12));
  Tensor3 sigma = -p * Tensor3::Identity();
  Mat<2> rate = Mat<2>::Zero(), spin = Mat<2>::Zero();
  const Substeps unused{2.0, 32};
  // A small shear increment: Hooke's law, no plastic strain.
  rate(0, 1) = rate(1, 0) = 1.0;  // γ̇ = 2 1/s
  StressUpdate u = m.update<2>(sigma, rho, rate, spin, dt, unused, Tensor3::Zero());
  CHECK(u.elastic);
  CHECK(u.sigma(0, 1) == Approx(2.0 * m.G * dt));
  CHECK(u.sigma.trace() == Approx(-3.0 * p));
  // Far past μ_s p: τ on μ(I) p at the I of its own plastic rate, the pressure the density's.
  sigma(0, 1) = sigma(1, 0) = 0.9 * m.mu_2 * p;
  rate(0, 1) = rate(1, 0) = 50.0;
  u = m.update<2>(sigma, rho, rate, spin, dt, unused, Tensor3::Zero());
  REQUIRE_FALSE(u.elastic);
  Tensor3 s = u.sigma + p * Tensor3::Identity();
  const double tau = std::sqrt(0.5 * s.squaredNorm());
  CHECK(u.sigma.trace() == Approx(-3.0 * p).epsilon(1e-14));
  CHECK(tau == Approx(m.friction(m.inertial_number(u.plastic_shear_rate, p)) * p).epsilon(1e-12));
  CHECK(u.plastic_strain_increment == Approx(u.plastic_shear_rate * dt / std::sqrt(3.0)).epsilon(1e-12));
  // Below the critical density: no stress at all, whatever it carried.
  u = m.update<2>(sigma, 0.999 * m.state.rho_c, rate, spin, dt, unused, Tensor3::Zero());
  CHECK(u.sigma.isZero(0.0));
  CHECK(m.is_stress_free(u.sigma, 0.999 * m.state.rho_c));
  CHECK_FALSE(m.is_stress_free(u.sigma, rho));
}

TEST_CASE("mu(I): an inconsistent set of keys is refused, naming them", "[material][mu_i][case]") {
  const std::string base = R"(
[material]
model = "mu_i"
density = 1500.0
youngs_modulus = 1e6
poisson_ratio = 0.3
friction_angle = 20.9
[column]
width = 0.04
height = 0.04
[bed]
length = 0.2
[numerics]
particle_spacing = 0.004
)";
  auto error_of = [&](const Overrides& ov) {
    try {
      load_case_from_string(base, "mu.toml", ov);
    } catch (const CaseError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  using Catch::Matchers::Contains;
  CHECK_THAT(error_of({{"material.dynamic_friction_angle", "20"}}), Contains("[material] dynamic_friction_angle"));
  CHECK_THAT(error_of({{"material.critical_density", "2500"}, {"material.density", "2400"}}),
             Contains("[material] critical_density") && Contains("grain_density"));
  CHECK_THAT(error_of({{"material.pressure", "\"rate\""}}), Contains("[material] pressure"));
  CHECK_THAT(error_of({{"material.cohesion", "10"}}), Contains("[material] cohesion"));
  // The defaults: the model's own (no η term), and the glass beads.
  const Case c = load_case_from_string(base, "mu.toml");
  CHECK(c.pressure == "state");
  CHECK(c.diffusion == "artificial_viscosity");
  CHECK(c.density_update == "continuity");
  const Material m = Material::from_case(c);
  CHECK(m.name() == "mu_i");
  CHECK(m.arrest_angle() == Approx(20.9));
}
