// One phase of the step on its own: the momentum (Solver::accelerations) on a hand-made particle
// set, with no case file and no builder: the case only supplies the material and the numerics.
#include <catch2/catch.hpp>

#include <cmath>

#include "case/case.hpp"
#include "solver/solver.hpp"

using namespace gransph;

namespace {
const char* numbers = R"(
[material]
density = 2000.0
youngs_modulus = 1.0e6
poisson_ratio = 0.3
friction_angle = 30.0
[column]
width = 0.1
height = 0.1
[bed]
length = 0.1
[numerics]
particle_spacing = 0.005
)";

// σ linear in x and y: ∇·σ = (kxx + kxy, kxy + kyy), compressive over the lattice.
constexpr double p0 = 2000.0, kxx = -1.0e4, kxy = 3.0e3, kyy = 5.0e3;  // [Pa], [Pa/m]
Tensor3 linear_stress(const Vec<2>& x) {
  Tensor3 s = Tensor3::Zero();
  s(0, 0) = -p0 + kxx * x.x(), s(1, 1) = -p0 + kyy * x.y(), s(2, 2) = -p0;
  s(0, 1) = s(1, 0) = kxy * (x.x() + x.y());
  return s;
}
}  // namespace

TEST_CASE("the momentum phase alone: a hand-made lattice under a linear stress gets div(sigma)/rho + g",
          "[solver][phase]") {
  const Case c = load_case_from_string(numbers, "hand_made.toml");
  const double dx = c.particle_spacing, rho = c.density;
  const int n = 24;  // 0.12 m square: its middle is more than the support 2h = 2.4 Δx from every edge
  Particles<2> hand;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      hand.add(Vec<2>((i + 0.5) * dx, (j + 0.5) * dx), rho * dx * dx, rho, -p0 * Tensor3::Identity(), Kind::material);
  Solver<2> s(c, std::move(hand));
  Particles<2>& p = s.particles();
  REQUIRE(p.n_material == std::size_t(n * n));
  REQUIRE(p.size() == p.n_material);  // no bed, no walls: nothing but the hand-made set
  const Vec<2> g = s.gravity();
  auto interior = [&](const Vec<2>& x) {
    const double margin = 3.0 * dx, side = n * dx;
    return x.x() > margin && x.x() < side - margin && x.y() > margin && x.y() < side - margin;
  };
  // A uniform stress pushes nothing: the interior falls at g, to round-off of the pair sums
  // (Σ_b V_b ∇W_ab vanishes on a full lattice by its symmetry).
  for (std::size_t a = 0; a < p.n_material; ++a)
    if (interior(p.x[a])) CHECK((p.a[a] - g).norm() < 1e-9 * p0 / (rho * dx));
  // A linear stress, set by hand and the phase called alone.
  for (std::size_t a = 0; a < p.n_material; ++a) p.sigma[a] = linear_stress(p.x[a]);
  s.accelerations();
  const Vec<2> expected = g + Vec<2>(kxx + kxy, kxy + kyy) / rho;
  double worst = 0.0;
  Vec<2> total = Vec<2>::Zero();
  double scale = 0.0;
  for (std::size_t a = 0; a < p.n_material; ++a) {
    total += p.mass[a] * (p.a[a] - g);
    scale += p.mass[a] * (p.a[a] - g).norm();
    if (interior(p.x[a])) worst = std::max(worst, (p.a[a] - expected).norm() / (expected - g).norm());
  }
  // The symmetric form (σ_a/ρ_a² + σ_b/ρ_b²)·∇W gives a linear field's divergence times the
  // lattice's kernel moment m = −Σ_b V_b x_ab,x² F_ab (1 for the continuous kernel): the cubic
  // spline at h = 1.2 Δx has m = 0.99079 on a square lattice, so the phase's error in the interior
  // is 1 − m, to round-off.
  double m = 0.0;
  for (int j = -3; j <= 3; ++j)
    for (int i = -3; i <= 3; ++i)
      if (i || j) m -= (i * dx) * (i * dx) * dx * dx * s.kernel().gradient_factor(std::hypot(i, j) * dx);
  INFO("the lattice's kernel moment " << m << "; the largest relative error of div(sigma)/rho in the interior " << worst);
  CHECK(m == Approx(0.99079).epsilon(1e-5));
  CHECK(worst == Approx(1.0 - m).epsilon(1e-6));
  // Pairs push each other equally and oppositely: the stress moves no momentum, edges included.
  CHECK(total.norm() < 1e-12 * scale);
}
