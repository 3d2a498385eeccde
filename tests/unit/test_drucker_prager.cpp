// Drucker–Prager: parameters, return mapping and tension cut on random stress states, the
// plastic multiplier's consistency.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "material/diffusion.hpp"
#include "material/drucker_prager.hpp"

using namespace gransph;

namespace {
Tensor3 random_stress(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Tensor3 s;
  s << u(rng), u(rng), 0, 0, u(rng), 0, 0, 0, u(rng);
  s(1, 0) = s(0, 1);
  s(0, 0) -= 0.5 * scale;  // mostly compressive, some tensile
  return s;
}
}  // namespace

TEST_CASE("Drucker–Prager parameters match cases/reference/README.md", "[material]") {
  // α_φ against cases/reference/README.md's table, and the model's α and κ being the reference ones: test_reference.cpp.
  const auto m = DruckerPrager::from_parameters(5.84e6, 0.3, 30.0, 0.0, 0.0);
  CHECK(m.G == Approx(2.246e6).epsilon(1e-3));
  CHECK(m.K == Approx(5.84e6 / (3 * (1 - 0.6))).epsilon(1e-12));
  CHECK(m.kappa == 0.0);
}

TEST_CASE("corrections leave every stress on or inside the cone, never in tension", "[material]") {
  std::mt19937 rng(7);
  for (double c : {0.0, 500.0}) {
    const auto m = DruckerPrager::from_parameters(5.84e6, 0.3, 25.0, 5.0, c);
    for (int k = 0; k < 20000; ++k) {
      Tensor3 s = random_stress(rng, 1e4);
      const Tensor3 before = s;
      tension_crack(m, s);
      const double dp = return_to_yield(m, s);
      const Invariants v = invariants(s);
      const double scale = 1e4;
      // on or inside: f ≤ 0 (round-off margin), and I₁ at most the apex κ/α_φ
      REQUIRE(yield_function(m, s) <= 1e-9 * scale);
      REQUIRE(v.I1 <= m.kappa / m.alpha_phi + 1e-9 * scale);
      REQUIRE(dp >= 0.0);
      // shear components untouched by the tension cut; symmetric stays symmetric
      REQUIRE((s - s.transpose()).norm() <= 1e-12 * scale);
      if (yield_function(m, before) <= 0.0) REQUIRE((s - before).norm() == 0.0);  // inside: unchanged
    }
  }
}

TEST_CASE("return mapping scales the deviator only; tension cut shifts normal stresses only", "[material]") {
  const auto m = DruckerPrager::from_parameters(1e6, 0.3, 30.0, 0.0, 0.0);
  Tensor3 s = Tensor3::Zero();
  s(0, 0) = -1000, s(1, 1) = -3000, s(2, 2) = -2000, s(0, 1) = 2000;
  const Invariants before = invariants(s);
  return_to_yield(m, s);
  const Invariants after = invariants(s);
  CHECK(after.I1 == Approx(before.I1));
  CHECK(std::sqrt(after.J2) == Approx(-m.alpha_phi * before.I1));
  CHECK((after.s / std::sqrt(after.J2) - before.s / std::sqrt(before.J2)).norm() < 1e-12);

  Tensor3 t = Tensor3::Zero();
  t(0, 0) = 500, t(1, 1) = -100, t(2, 2) = 200, t(0, 1) = 50;
  tension_crack(m, t);
  CHECK(t.trace() == Approx(0.0).margin(1e-9));  // c = 0: I₁ back to the apex, 0
  CHECK(t(0, 1) == 50.0);
  CHECK(t(0, 0) - t(1, 1) == Approx(600.0));
}

TEST_CASE("the plastic multiplier keeps a loading stress on the yield surface", "[material]") {
  // On the cone, one explicit step with λ̇ of I&G 9 leaves f = O(Δt²); elastic and unloading
  // steps have λ̇ = 0.
  const auto m = DruckerPrager::from_parameters(5.84e6, 0.3, 30.0, 10.0, 0.0);
  Tensor3 s = Tensor3::Zero();
  s(0, 0) = s(1, 1) = s(2, 2) = -1e4;
  s(0, 1) = s(1, 0) = 3.0 * m.alpha_phi * 1e4;  // √J₂ = τ = 3α_φ p: on the cone
  REQUIRE(std::abs(yield_function(m, s)) < 1e-9 * 1e4);
  Tensor3 rate = Tensor3::Zero();
  rate(0, 1) = rate(1, 0) = 0.5;  // shear rate γ̇ = 1/s, loading
  const double lambda = plastic_multiplier(m, s, rate);
  CHECK(lambda > 0.0);
  for (double dt : {1e-6, 1e-7}) {
    const Tensor3 I = Tensor3::Identity();
    const Invariants v = invariants(s);
    const Tensor3 rate_sigma = m.lambda_e * rate.trace() * I + 2 * m.G * rate -
                               lambda * (3 * m.K * m.alpha_psi * I + m.G / std::sqrt(v.J2) * v.s);
    const Tensor3 next = s + dt * rate_sigma;
    CHECK(std::abs(yield_function(m, next)) < 10.0 * (m.G * dt) * (m.G * dt) / 1e4 + 1e-9);
  }
  CHECK(plastic_multiplier(m, s, Tensor3(-rate)) == 0.0);  // unloading
  Tensor3 inside = s;
  inside(0, 1) = inside(1, 0) = 0.5 * s(0, 1);
  CHECK(plastic_multiplier(m, inside, rate) == 0.0);  // elastic
}

TEST_CASE("diffusion coefficient: the options and the clip", "[material]") {
  const auto m = DruckerPrager::from_parameters(5.84e6, 0.3, 30.0, 0.0, 0.0);
  Tensor3 s = Tensor3::Zero();
  s(0, 0) = s(1, 1) = s(2, 2) = -1000;
  Tensor3 rate = Tensor3::Zero();
  rate(0, 1) = rate(1, 0) = 5.0;  // |ε̇| = √(½ ε̇:ε̇) = 5
  DiffusionParameters p{Diffusion::dp, 0.01, 100.0, 2, m.sin_phi};
  CHECK(diffusion_coefficient(p, m, s, rate, 3.0) == Approx(m.alpha_phi * 3000 / (2 * 5.0)));
  p.model = Diffusion::mc;
  CHECK(diffusion_coefficient(p, m, s, rate, 3.0) == Approx(1000 * 0.5 / (2 * 5.0)));
  p.model = Diffusion::eta0;
  CHECK(diffusion_coefficient(p, m, s, rate, 3.0) == 3.0);
  p.model = Diffusion::none;
  CHECK(diffusion_coefficient(p, m, s, rate, 3.0) == 0.0);
  p.model = Diffusion::dp;
  CHECK(diffusion_coefficient(p, m, s, Tensor3::Zero(), 3.0) == 100.0);  // at rest: η_max
  CHECK(diffusion_coefficient(p, m, Tensor3::Zero(), rate, 3.0) == 0.01);  // no pressure: η_min
}

namespace {
// A stress on the cone (p = 10 kPa, ψ = 0) whose deviator points 60° away from a pure shear strain
// rate γ̇ = 2ε̇_xy along the direction (xx − yy)/2 ↔ xy, no spin: with tr ε̇ = 0 and ψ = 0 the cone's
// radius R stays √J₂ = 3α_φ p, and the exact path turns the deviator onto the shear direction.
struct ShearTurn {
  DruckerPrager m = DruckerPrager::from_parameters(1e6, 0.3, 25.0, 0.0, 0.0);
  double p = 1e4, R = 3.0 * m.alpha_phi * p, gamma_dot = 10.0;
  Tensor3 sigma() const {
    Tensor3 s = -p * Tensor3::Identity();
    const double angle = M_PI / 3.0;  // from the shear direction: s_xx = −s_yy = R cos, s_xy = R sin
    s(0, 0) += R * std::sin(angle), s(1, 1) -= R * std::sin(angle);
    s(0, 1) = s(1, 0) = R * std::cos(angle);
    return s;
  }
  Mat<2> rate() const { return (Mat<2>() << 0.0, 0.5 * gamma_dot, 0.5 * gamma_dot, 0.0).finished(); }
  // The step of elastic increment Λ = 2GΔt|ė|/R (|ė| = γ̇/2)
  double dt_of(double increment) const { return increment * R / (2.0 * m.G * 0.5 * gamma_dot); }
};
}  // namespace

TEST_CASE("stress sub-steps: the integrated stress does not depend on the step", "[material]") {
  const ShearTurn c;
  const Tensor3 start = c.sigma();
  REQUIRE(std::abs(yield_function(c.m, start)) < 1e-9 * c.p);
  const Mat<2> rate = c.rate(), spin = Mat<2>::Zero();
  // Over a total elastic increment Λ = 4 (a flow's step at C_cfl ≈ 0.2): the reference is 20 000
  // explicit updates of Λ = 2e-4 each. The exact path turns the deviator by 2 atan(tan 30° e^{−4}),
  // from 60° to 1.2° off the shear direction.
  const double T = c.dt_of(4.0);
  Tensor3 reference = start;
  double reference_plastic = 0.0;
  for (int k = 0; k < 20000; ++k) {
    const StressUpdate u = update_stress<2>(c.m, reference, rate, spin, T / 20000);
    reference = u.sigma, reference_plastic += u.plastic_strain_increment;
  }
  const double exact_normal = std::sin(2.0 * std::atan(std::tan(M_PI / 6.0) * std::exp(-4.0)));
  REQUIRE(reference(0, 0) + c.p == Approx(c.R * exact_normal).epsilon(0.01));
  // The error in the deviator, over R
  auto error = [&](const Tensor3& s) { return (s - reference).norm() / c.R; };
  // One step of Λ = 4 in sub-steps of Λ ≤ 2 (2 sub-steps), ≤ 0.5 (8) and ≤ 0.125 (32): the error
  // falls with the sub-step (first order at the finest).
  const StressUpdate coarse = integrate_stress<2>(c.m, start, rate, spin, T, Substeps{2.0, 32});
  const StressUpdate medium = integrate_stress<2>(c.m, start, rate, spin, T, Substeps{0.5, 32});
  const StressUpdate fine = integrate_stress<2>(c.m, start, rate, spin, T, Substeps{0.125, 32});
  CHECK(substep_count<2>(c.m, start, rate, T, Substeps{0.5, 32}) == 8);
  // One explicit update of Λ = 4 (max_substeps = 1, Bui et al.): λ̇ of the start removes the part of
  // the increment along the start's deviator and leaves the rest.
  const StressUpdate single = integrate_stress<2>(c.m, start, rate, spin, T, Substeps{2.0, 1});
  INFO("deviator error / R: one update " << error(single.sigma) << ", Λ_max 2: " << error(coarse.sigma)
                                          << ", 0.5: " << error(medium.sigma) << ", 0.125: " << error(fine.sigma));
  CHECK(error(fine.sigma) < 0.5 * error(medium.sigma));
  CHECK(error(medium.sigma) < error(coarse.sigma));
  CHECK(error(coarse.sigma) < 0.1 * error(single.sigma));  // 0.03 against 0.37 of R
  CHECK(error(fine.sigma) < 0.01);
  CHECK(fine.plastic_strain_increment == Approx(reference_plastic).epsilon(0.01));
}

TEST_CASE("stress sub-steps: an elastic step is one explicit update; no sub-steps in tension", "[material]") {
  const ShearTurn c;
  Tensor3 inside = c.sigma();
  inside(0, 1) *= 0.5, inside(1, 0) *= 0.5, inside(0, 0) = inside(1, 1) = -c.p;  // well inside the cone
  const double dt = c.dt_of(0.1);
  const StressUpdate one = update_stress<2>(c.m, inside, c.rate(), Mat<2>::Zero(), dt);
  const StressUpdate sub = integrate_stress<2>(c.m, inside, c.rate(), Mat<2>::Zero(), dt, Substeps{1e-3, 32});
  REQUIRE(one.elastic);
  CHECK((sub.sigma - one.sigma).norm() == 0.0);
  CHECK(sub.plastic_strain_increment == 0.0);
  // At the apex and dilating (tr ε̇ > 0): no cone to resolve, one update.
  Mat<2> dilating = c.rate();
  dilating(0, 0) = dilating(1, 1) = 1.0;
  CHECK(substep_count<2>(c.m, Tensor3::Zero(), dilating, dt, Substeps{2.0, 32}) == 1);
  // The cap
  CHECK(substep_count<2>(c.m, c.sigma(), c.rate(), c.dt_of(1000.0), Substeps{2.0, 32}) == 32);
}

namespace {
// Whether the sub-steps of integrate_stress pass through the apex of the cone (the 3D update's path).
bool touched_apex(const DruckerPrager& m, const Tensor3& sigma, const Mat<2>& rate, const Mat<2>& spin, double dt,
                  const Substeps& sub) {
  const int n = substep_count<2>(m, sigma, rate, dt, sub);
  Tensor3 s = sigma;
  for (int k = 0; k < n; ++k) {
    s = update_stress<3>(m, s, Mat<3>(embed<2>(rate)), Mat<3>(embed<2>(spin)), dt / n).sigma;
    if (m.at_apex(s, 1e-6 * 1e4)) return true;
  }
  return false;
}
}  // namespace

TEST_CASE("the plane-strain update is the 3D update of a plane-strain state, to round-off", "[material]") {
  // Dim = 2 works on σ_xx, σ_yy, σ_xy, σ_zz alone; the 3D update of the same state, with ε̇ and ω
  // embedded (no z parts), must give the same stress and plastic strain: random states inside, on
  // and past the cone, loading and unloading, with cohesion and dilatancy, one update and sub-steps.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int yielded = 0, substepped = 0;
  for (double c : {0.0, 300.0}) {
    const auto m = DruckerPrager::from_parameters(2e6, 0.3, 30.0, 8.0, c);
    for (int k = 0; k < 5000; ++k) {
      const Tensor3 sigma = random_stress(rng, 1e4);
      Mat<2> grad;
      grad << u(rng), u(rng), u(rng), u(rng);
      const Mat<2> rate = 0.5 * (grad + grad.transpose()), spin = 0.5 * (grad - grad.transpose());
      const double dt = 1e-4 * (1.0 + 9.0 * (u(rng) + 1.0));
      const Substeps sub{2.0, 32};
      const StressUpdate a = integrate_stress<2>(m, sigma, rate, spin, dt, sub);
      const StressUpdate b = integrate_stress<3>(m, sigma, Mat<3>(embed<2>(rate)), Mat<3>(embed<2>(spin)), dt, sub);
      // A path through the apex (stress-free) is the one exception: there the cone's radius
      // κ − α_φ I₁ is round-off, and its sign decides whether λ̇ applies in the next sub-step (with
      // dilatancy it moves the pressure, and the strain is booked to λ̇ or to the return).
      const bool apex = touched_apex(m, sigma, rate, spin, dt, sub);
      if (apex) continue;
      REQUIRE((a.sigma - b.sigma).norm() <= 1e-12 * (1e4 + sigma.norm()));
      REQUIRE(a.plastic_strain_increment == Approx(b.plastic_strain_increment).epsilon(1e-9).margin(1e-15));
      REQUIRE(a.elastic == b.elastic);
      yielded += !a.elastic;
      substepped += substep_count<2>(m, sigma, rate, dt, sub) > 1 && !a.elastic;
    }
  }
  INFO("yielding away from the apex " << yielded << ", of them in sub-steps " << substepped);
  CHECK(yielded > 1000);    // the compared states are not all elastic ...
  CHECK(substepped > 200);  // ... and some hundreds of them take sub-steps (372)
}
