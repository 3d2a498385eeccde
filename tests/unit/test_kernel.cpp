// Kernels: unit mass, the SPH gradient of a linear field, compact support.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/types.hpp"
#include "sph/kernel.hpp"

using namespace gransph;

namespace {
// Lattice sums around a particle at the origin: Σ V W and Σ V (u_b − u_a) ⊗ ∇_a W_ab.
struct LatticeSums {
  double w_sum = 0;
  Mat<2> grad = Mat<2>::Zero();
};
LatticeSums lattice(const Kernel& k, double dx, const Mat<2>& field_gradient, Vec<2> offset = Vec<2>::Zero()) {
  LatticeSums s;
  const int n = static_cast<int>(std::ceil(k.support() / dx)) + 1;
  const double V = dx * dx;
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j) {
      const Vec<2> xb = Vec<2>(i * dx, j * dx) + offset;
      const Vec<2> x_ab = -xb;
      const double r = x_ab.norm();
      s.w_sum += V * k.W(r);
      if (r == 0.0) continue;
      const Vec<2> gradW = k.gradient_factor(r) * x_ab;
      const Vec<2> du = field_gradient * xb;  // u linear: u_b − u_a = ∇u · x_ba
      s.grad += V * du * gradW.transpose();
    }
  return s;
}
}  // namespace

TEST_CASE("kernels integrate to one and vanish beyond 2h", "[kernel]") {
  for (auto type : {KernelType::cubic_spline, KernelType::wendland_c2}) {
    const double h = 0.01;
    Kernel k(type, h, 2);
    CHECK(k.W(2.0 * h) == 0.0);
    CHECK(k.W(2.5 * h) == 0.0);
    CHECK(k.gradient_factor(2.0 * h) == 0.0);
    // A fine lattice approximates ∫ W dA to O(dx²).
    const auto s = lattice(k, h / 40.0, Mat<2>::Zero());
    CHECK(s.w_sum == Approx(1.0).epsilon(1e-4));
    // The gradient factor is the derivative of W: central difference at a few radii.
    for (double q : {0.3, 0.9, 1.1, 1.7}) {
      const double r = q * h, e = 1e-6 * h;
      const double dWdr = (k.W(r + e) - k.W(r - e)) / (2 * e);
      CHECK(k.gradient_factor(r) * r == Approx(dWdr).epsilon(1e-6));
    }
  }
}

TEST_CASE("the SPH velocity gradient of a linear field in the interior", "[kernel]") {
  // On the solver's own lattice (h = 1.2 Δx), the plain sum Σ V_b (u_b − u_a) ⊗ ∇_a W_ab
  // (Bui et al. 2008) misses ∇u by the lattice's quadrature error, 0.9 % for the cubic spline
  // and 3.6 % for Wendland C2; the corrected gradient (the sum times A⁻¹, A = Σ V_b x_ba ⊗ ∇_a W_ab,
  // numerics.velocity_gradient = "corrected") reproduces it to round-off, also off-lattice.
  Mat<2> grad_u;
  grad_u << 0.3, 1.0, -0.4, -0.2;
  const double dx = 0.002;
  struct Expect { KernelType type; double plain_error; };
  for (auto [type, plain_error] : {Expect{KernelType::cubic_spline, 0.0093}, Expect{KernelType::wendland_c2, 0.0362}}) {
    Kernel k(type, 1.2 * dx, 2);
    const auto s = lattice(k, dx, grad_u);
    const auto A = lattice(k, dx, Mat<2>::Identity()).grad;
    INFO("kernel " << to_string(type) << " plain lattice sum of ∇u:\n" << s.grad);
    const double plain = (s.grad - grad_u).norm() / grad_u.norm();
    CHECK(plain == Approx(plain_error).margin(0.0005));
    CHECK((s.grad * A.inverse() - grad_u).norm() < 1e-12 * grad_u.norm());
    // Off the lattice (a particle displaced inside its cell), still exact when corrected.
    const Vec<2> shift(0.37 * dx, -0.21 * dx);
    const auto s2 = lattice(k, dx, grad_u, shift);
    const auto A2 = lattice(k, dx, Mat<2>::Identity(), shift).grad;
    CHECK((s2.grad * A2.inverse() - grad_u).norm() < 1e-12 * grad_u.norm());
    // Refining h/Δx makes the plain sum converge too.
    Kernel fine(type, 3.0 * dx, 2);
    CHECK((lattice(fine, dx, grad_u).grad - grad_u).norm() < 3e-4 * grad_u.norm());
  }
}
