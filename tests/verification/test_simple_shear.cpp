// Simple shear of a homogeneous Drucker–Prager block against the analytical elastic–perfectly
// plastic curve (docs/method.md §5, cases/reference/README.md): τ = Gγ up to τ_y, then a plateau, within 1 %.
#include <catch2/catch.hpp>

#include <cmath>

#include "case/case.hpp"
#include "diagnostics/diagnostics.hpp"
#include "reference/analytic.hpp"
#include "solver/solver.hpp"

using namespace gransph;

namespace {
Case shear_case(double phi, double k0) {
  return load_case(std::string(GRANSPH_SOURCE_DIR) + "/cases/simple_shear.toml",
                   {{"material.friction_angle", std::to_string(phi)}, {"shear.k0", std::to_string(k0)}});
}

// Runs to γ = 1 % and calls check(γ, block averages) at 50 strains.
template <class F>
void shear(const Case& c, F&& check) {
  Solver<2> s(c);
  const double end = c.end_time;
  for (int k = 1; k <= 50; ++k) {
    const double t_out = end * k / 50.0;
    while (s.time() < t_out - 1e-15) s.step(std::min(s.stable_dt(), t_out - s.time()));
    check(c.shear_rate * s.time(), measure_shear(s.particles(), c.shear_rate * s.time()));
  }
}
}  // namespace

TEST_CASE("simple shear, isotropic confinement: bilinear τ(γ) within 1 %", "[verification][shear]") {
  struct Row { double phi, tau_y; };
  for (auto [phi, tau_y] : {Row{30.0, 4804.0}, Row{19.8, 3324.0}}) {  // cases/reference/README.md
    const Case c = shear_case(phi, 1.0);
    const auto m = DruckerPrager::from_parameters(c.youngs_modulus, c.poisson_ratio, phi, 0.0, 0.0);
    REQUIRE(m.G == Approx(2.246e6).epsilon(1e-3));
    const double tau_y_exact = reference::simple_shear_yield_isotropic(m.alpha_phi, m.kappa, c.shear_pressure);
    REQUIRE(tau_y_exact == Approx(tau_y).epsilon(1e-3));
    const double gamma_y = tau_y_exact / m.G;
    shear(c, [&](double gamma, const ShearDiagnostics& d) {
      const double expected = std::min(m.G * gamma, tau_y_exact);
      INFO("phi " << phi << " gamma " << gamma << " tau " << d.shear_stress << " expected " << expected);
      CHECK(d.shear_stress == Approx(expected).epsilon(0.01));
      CHECK(d.I1 == Approx(-3.0 * c.shear_pressure).epsilon(1e-3));  // ψ = 0: no plastic volume change
      // ψ = 0: ε̄_p = γ_p/√3 once yielding
      CHECK(d.plastic_strain == Approx(std::max(0.0, gamma - gamma_y) / std::sqrt(3.0)).margin(2e-5));
    });
  }
}

TEST_CASE("simple shear from a K0 state yields at τ_y = √((κ − α_φ I₁)² − J₂,₀)", "[verification][shear]") {
  const Case c = shear_case(30.0, 0.5);
  const auto m = DruckerPrager::from_parameters(c.youngs_modulus, c.poisson_ratio, 30.0, 0.0, 0.0);
  const double tau_y = reference::simple_shear_yield_k0(m.alpha_phi, m.kappa, c.shear_pressure, 0.5);
  REQUIRE(tau_y == Approx(1386.8).epsilon(1e-3));  // cases/reference/README.md
  const double gamma_y = tau_y / m.G;
  shear(c, [&](double gamma, const ShearDiagnostics& d) {
    INFO("gamma " << gamma << " tau " << d.shear_stress);
    if (gamma < 0.98 * gamma_y) {
      CHECK(d.shear_stress == Approx(m.G * gamma).epsilon(0.01));
      CHECK(d.plastic_strain == 0.0);
    } else {
      // On the cone from then on; τ keeps rising slowly as plastic flow relaxes the normal
      // stress difference, but never above the isotropic value 3α_φ p_mean.
      const double on_cone = reference::cone_sqrt_J2(m.alpha_phi, m.kappa, d.I1);
      CHECK(d.sqrt_J2 == Approx(on_cone).epsilon(1e-6));
      CHECK(d.shear_stress >= 0.99 * tau_y);
      CHECK(d.shear_stress <= on_cone * (1 + 1e-9));
    }
  });
}
