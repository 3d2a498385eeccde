// The μ(I) material in a homogeneous block under prescribed simple shear (cases/simple_shear.toml with
// material.model = "mu_i"): once the elastic transient has passed, τ/p is μ(I) at the imposed rate,
// I = γ̇ d/√(p/ρ_s) (all of γ̇ plastic in steady shear), within 1 %; at a quasi-static rate it is μ_s.
// The shear keeps the volume (the velocity field is linear: the corrected gradient's ∇·u is 0), so the
// density and the state pressure stay at the confinement's.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "case/case.hpp"
#include "diagnostics/diagnostics.hpp"
#include "material/mu_i.hpp"
#include "solver/solver.hpp"

using namespace gransph;

TEST_CASE("mu(I) simple shear: tau/p = mu(I) at the imposed rate, mu_s when quasi-static", "[verification][shear][mu_i]") {
  // d = 5 cm puts I₀ = 0.279 within reach of a few γ̇ (I = γ̇ d/√(p/ρ_s) = 0.025 γ̇ at 10 kPa).
  for (const double rate : {0.1, 4.0, 12.0, 40.0}) {
    const double gamma_end = 0.03;
    const Case c = load_case(std::string(GRANSPH_SOURCE_DIR) + "/cases/simple_shear.toml",
                             {{"material.model", "\"mu_i\""}, {"material.friction_angle", "20.9"},
                              {"material.grain_diameter", "0.05"}, {"shear.rate", std::to_string(rate)},
                              {"case.end_time", std::to_string(gamma_end / rate)}});
    const MuI m = MuI::from_case(c);
    Solver<2> s(c);
    ShearDiagnostics d{};
    for (int k = 1; k <= 3; ++k) {  // at γ = 1, 2, 3 %: steady
      const double t = c.end_time * k / 3.0;
      while (s.time() < t - 1e-15) s.step(std::min(s.stable_dt(), t - s.time()));
      d = measure_shear(s.particles(), rate * s.time());
      const double p = -d.I1 / 3.0;
      const double I = m.inertial_number(rate, p);
      INFO("rate " << rate << " 1/s, gamma " << d.shear_strain << ": I " << I << ", tau/p " << d.sqrt_J2 / p << ", mu(I) "
                   << m.friction(I));
      // Isochoric: the confinement's pressure; 1 % of it is a volumetric strain of 2e-5 (K = 4.9 MPa), the
      // lattice's ∇·u at this distortion.
      CHECK(p == Approx(c.shear_pressure).epsilon(0.01));
      CHECK(d.sqrt_J2 / p == Approx(m.friction(I)).epsilon(0.01));
      if (rate < 1.0) CHECK(d.sqrt_J2 / p == Approx(m.mu_s).epsilon(0.01));
    }
  }
}
