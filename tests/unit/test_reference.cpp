// The analytic reference values (src/reference/analytic.hpp) against the numbers written down in
// cases/reference/README.md and in the case files' comments, so that a slip in a formula
// the tests and the report both rely on shows here rather than as a shifted band.
#include <catch2/catch.hpp>

#include <string>

#include "case/case.hpp"
#include "material/drucker_prager.hpp"
#include "reference/analytic.hpp"

using namespace gransph;
namespace ref = gransph::reference;

TEST_CASE("α_φ and κ match cases/reference/README.md and the block's case file", "[reference]") {
  // cases/reference/README.md: α_φ for the friction angles in use.
  CHECK(ref::drucker_prager_alpha(19.8) == Approx(0.11081).margin(1e-5));
  CHECK(ref::drucker_prager_alpha(21.9) == Approx(0.12154).margin(1e-5));
  CHECK(ref::drucker_prager_alpha(25.0) == Approx(0.13686).margin(1e-5));
  CHECK(ref::drucker_prager_alpha(30.0) == Approx(0.16013).margin(1e-5));
  CHECK(ref::drucker_prager_alpha(35.0) == Approx(0.18150).margin(1e-5));
  CHECK(ref::drucker_prager_alpha(0.0) == 0.0);
  // cases/validation/block_slope_35.toml: c = 500 Pa, φ = 25° gives κ = 440 Pa.
  CHECK(ref::drucker_prager_kappa(500.0, 25.0) == Approx(440.0).margin(0.5));
  CHECK(ref::drucker_prager_kappa(0.0, 25.0) == 0.0);
  // The material model uses the same definitions (one α, one κ).
  const auto m = DruckerPrager::from_parameters(5.84e6, 0.3, 25.0, 5.0, 500.0);
  CHECK(m.alpha_phi == ref::drucker_prager_alpha(25.0));
  CHECK(m.alpha_psi == ref::drucker_prager_alpha(5.0));
  CHECK(m.kappa == ref::drucker_prager_kappa(500.0, 25.0));
  CHECK(alpha_of_angle(30.0) == ref::drucker_prager_alpha(30.0));
}

TEST_CASE("simple-shear yield stresses match cases/reference/README.md", "[reference]") {
  const double G = 5.84e6 / (2 * 1.3), p = 1e4;  // 2.246 MPa
  const double a30 = ref::drucker_prager_alpha(30.0), a198 = ref::drucker_prager_alpha(19.8);
  // Isotropic confinement p₀ = 10 kPa: τ_y = 3α_φ p₀ and γ_y = τ_y/G.
  CHECK(ref::simple_shear_yield_isotropic(a30, 0.0, p) == Approx(4804.0).epsilon(1e-3));
  CHECK(ref::simple_shear_yield_isotropic(a198, 0.0, p) == Approx(3324.0).epsilon(1e-3));
  CHECK(ref::simple_shear_yield_isotropic(a30, 0.0, p) / G == Approx(2.139e-3).epsilon(1e-3));
  CHECK(ref::simple_shear_yield_isotropic(a198, 0.0, p) / G == Approx(1.480e-3).epsilon(1e-3));
  // From K₀ = 0.5, p_v = 10 kPa: I₁ = −20 kPa, J₂,₀ = (5 kPa)²/3, τ_y = 1386.8 Pa, γ_y = 6.17e-4.
  CHECK(ref::k0_state_I1(p, 0.5) == Approx(-2e4));
  CHECK(ref::k0_state_J2(p, 0.5) == Approx(25e6 / 3));
  CHECK(ref::simple_shear_yield_k0(a30, 0.0, p, 0.5) == Approx(1386.8).epsilon(1e-4));
  CHECK(ref::simple_shear_yield_k0(a30, 0.0, p, 0.5) / G == Approx(6.17e-4).epsilon(1e-3));
  // K₀ = 1 is the isotropic state, with or without cohesion (τ_y = κ + 3α_φ p₀, docs/method.md §5).
  for (double kappa : {0.0, 440.0}) {
    CHECK(ref::simple_shear_yield_k0(a30, kappa, p, 1.0) ==
          Approx(ref::simple_shear_yield_isotropic(a30, kappa, p)).epsilon(1e-12));
    CHECK(ref::cone_sqrt_J2(a30, kappa, -3 * p) == Approx(ref::simple_shear_yield_isotropic(a30, kappa, p)).epsilon(1e-12));
  }
}

TEST_CASE("sliding blocks match the case files' comments", "[reference]") {
  // cases/validation/block_slope_35.toml: a rigid block, θ = 35°, δ = 20°: 2.70 m/s².
  CHECK(ref::rigid_block_acceleration(9.81, 35.0, 20.0) == Approx(2.70).margin(0.005));
  // Below δ it does not slide.
  CHECK(ref::rigid_block_acceleration(9.81, 10.0, 20.0) < 0.0);
  // cases/validation/block_slope_35_granular.toml: 3α_φ = 0.411 < tan δ = 0.466 for φ = δ = 25°,
  // and sliding on its own base at 35°: 2.33 m/s².
  CHECK(ref::base_shear_friction(ref::drucker_prager_alpha(25.0), 0.0, 300.0) == Approx(0.411).margin(5e-4));
  CHECK(std::tan(25.0 * ref::degree) == Approx(0.466).margin(5e-4));
  CHECK(ref::granular_block_acceleration(9.81, 35.0, 25.0) == Approx(2.33).margin(0.005));
  // The same from the case file's own parameters.
  const Case c = load_case(std::string(GRANSPH_SOURCE_DIR) + "/cases/validation/block_slope_35_granular.toml");
  CHECK(ref::granular_block_acceleration(c.gravity, c.inclination, c.friction_angle) == Approx(2.33).margin(0.005));
  // With cohesion the base friction grows by κ/p.
  CHECK(ref::base_shear_friction(0.1, 440.0, 300.0) == Approx(0.3 + 440.0 / 300.0));
  // The inverse: the friction a sliding base carries, from the acceleration.
  for (double mu : {0.0, 0.3640, 0.411})
    CHECK(ref::sliding_friction(9.81, 35.0, ref::sliding_acceleration(9.81, 35.0, mu)) == Approx(mu).margin(1e-12));
}

TEST_CASE("the Rankine active wedge is at 45° + φ/2", "[reference]") {
  // cases/reference/README.md: ≈ 55° for the Bui column's φ = 19.8°.
  CHECK(ref::rankine_active_angle(19.8) == Approx(54.9));
  CHECK(ref::rankine_active_angle(30.0) == 60.0);
}
