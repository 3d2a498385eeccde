// The pair formulas (solver/pair_terms.hpp) alone, on a hand-made lattice of particles (no case): the
// corrected velocity gradient of a linear field is exact, a uniform stress exerts no force on an
// interior particle, and the two-lane type gives each pair the very bits the scalar type gives it.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "particles/particles.hpp"
#include "solver/pair_terms.hpp"
#include "sph/neighbours.hpp"

using namespace gransph;

namespace {

constexpr double dx = 0.01, rho0 = 2000.0;

// A square lattice of n × n material particles, spacing dx, density ρ₀ (V = dx²), at rest.
struct Lattice {
  Particles<2> p;
  std::vector<double> volume;
  Kernel kernel{KernelType::cubic_spline, 1.2 * dx, 2};
  NeighbourList<2> nbr;
  std::size_t middle;
  explicit Lattice(int n) {
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) p.add(Vec<2>(i * dx, j * dx), rho0 * dx * dx, rho0, Tensor3::Zero(), Kind::material);
    p.n_material = p.size();
    volume.assign(p.size(), dx * dx);
    nbr.build(p.x, p.n_material, kernel);
    middle = static_cast<std::size_t>((n / 2) * n + n / 2);
  }
  pairs::Neighbour<2, double> neighbour(std::uint32_t q, std::size_t a) const {
    return pairs::neighbour<double>(p, nbr, volume, {q}, {nbr.j(q)}, p.x[a], p.u[a]);
  }
};

}  // namespace

TEST_CASE("pair terms: the corrected velocity gradient of a linear field is exact", "[pairs]") {
  Lattice l(11);
  Mat<2> G;
  G << 0.3, -1.7, 2.2, 0.05;  // u = G x: any linear field
  for (std::size_t i = 0; i < l.p.size(); ++i) l.p.u[i] = G * l.p.x[i];
  Mat<2> grad_u = Mat<2>::Zero(), A = Mat<2>::Zero();
  for (auto q = l.nbr.begin(l.middle); q < l.nbr.end(l.middle); ++q)
    pairs::add_velocity_gradient<2, true>(grad_u.data(), A.data(), l.neighbour(q, l.middle));
  // Σ V_b (u_b − u_a) ⊗ ∇W = G A with A = −Σ V_b x_ab ⊗ ∇W (upper triangle summed): G A A⁻¹ = G.
  A(1, 0) = A(0, 1);
  const Mat<2> corrected = grad_u * A.inverse();
  CHECK((corrected - G).norm() < 1e-12 * G.norm());
  // The standard form is G A: A is the identity only to the kernel's lattice error (a few %).
  CHECK((A - Mat<2>::Identity()).norm() > 1e-6);
  CHECK((A - Mat<2>::Identity()).norm() < 0.05);
}

TEST_CASE("pair terms: a uniform stress exerts no force on an interior particle", "[pairs]") {
  Lattice l(11);
  Mat<2> s;
  s << -3e4, 1.2e3, 1.2e3, -1.1e4;  // σ/ρ², the same for every particle
  s /= rho0 * rho0;
  const pairs::Dissipation d{0.01 * 1.44 * dx * dx, 1.2 * dx, 300.0, 0.1, 0.0, false, false};
  std::array<double, 2> acc{};
  double scale = 0.0;  // the sum of the pair forces' magnitudes, for the round-off bound
  for (auto q = l.nbr.begin(l.middle); q < l.nbr.end(l.middle); ++q) {
    std::array<double, 2> f{};
    pairs::add_force<2, false, false>(f, l.neighbour(q, l.middle), [&](int i, int k) { return 2.0 * s(i, k); }, 0.0,
                                      1.0 / rho0, rho0, rho0, 0.0, d);
    acc[0] += f[0], acc[1] += f[1], scale += std::hypot(f[0], f[1]);
  }
  REQUIRE(scale > 0.0);
  CHECK(std::hypot(acc[0], acc[1]) < 1e-13 * scale);
}

TEST_CASE("pair terms: two lanes give each pair the scalar type's bits", "[pairs]") {
  Lattice l(9);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (std::size_t i = 0; i < l.p.size(); ++i) l.p.u[i] = Vec<2>(U(rng), U(rng));
  const std::size_t a = l.middle;
  const pairs::Dissipation d{1e-6, 1.2 * dx, 300.0, 0.1, 0.05, false, false};
  Mat<2> s_a, s_b0, s_b1;
  s_a << U(rng), U(rng), U(rng), U(rng);
  s_b0 << U(rng), U(rng), U(rng), U(rng);
  s_b1 << U(rng), U(rng), U(rng), U(rng);
  const double eta_b0 = 1.0 + U(rng), eta_b1 = 1.0 + U(rng), rho_b0 = rho0 * (1 + 0.01 * U(rng)), rho_b1 = rho0;
  const std::uint32_t q0 = l.nbr.begin(a) + 1, q1 = q0 + 3;
  using L = Eigen::Array2d;
  const auto two = pairs::neighbour<L>(l.p, l.nbr, l.volume, {q0, q1}, {l.nbr.j(q0), l.nbr.j(q1)}, l.p.x[a], l.p.u[a]);
  std::array<L, 4> g2, A2;
  g2.fill(L::Zero()), A2.fill(L::Zero());
  pairs::add_velocity_gradient<2, true>(g2.data(), A2.data(), two);
  std::array<L, 2> viscous2{L::Zero(), L::Zero()}, artificial2{L::Zero(), L::Zero()};
  auto s2 = [&](int i, int k) -> L { return s_a(i, k) + L(s_b0(i, k), s_b1(i, k)); };
  pairs::add_force<2, true, false>(viscous2, two, s2, L(eta_b0, eta_b1), 0.5e-3, rho0, L(rho_b0, rho_b1), L(0.0), d);
  pairs::add_force<2, false, true>(artificial2, two, s2, L(eta_b0, eta_b1), 0.5e-3, rho0, L(rho_b0, rho_b1), L(0.0), d);
  for (int lane = 0; lane < 2; ++lane) {
    const std::uint32_t q = lane ? q1 : q0;
    const Mat<2>& s_b = lane ? s_b1 : s_b0;
    const auto one = l.neighbour(q, a);
    std::array<double, 4> g{}, A{};
    pairs::add_velocity_gradient<2, true>(g.data(), A.data(), one);
    for (int k = 0; k < 4; ++k) CHECK((g[k] == g2[k][lane] && A[k] == A2[k][lane]));
    std::array<double, 2> viscous{}, artificial{};
    auto s1 = [&](int i, int k) { return s_a(i, k) + s_b(i, k); };
    pairs::add_force<2, true, false>(viscous, one, s1, lane ? eta_b1 : eta_b0, 0.5e-3, rho0, lane ? rho_b1 : rho_b0, 0.0, d);
    pairs::add_force<2, false, true>(artificial, one, s1, lane ? eta_b1 : eta_b0, 0.5e-3, rho0, lane ? rho_b1 : rho_b0, 0.0, d);
    for (int i = 0; i < 2; ++i) CHECK((viscous[i] == viscous2[i][lane] && artificial[i] == artificial2[i][lane]));
  }
}

TEST_CASE("pair terms: the reconstructed artificial viscosity leaves a linear field alone and damps noise", "[pairs]") {
  // docs/method.md M42: on a simple shear with stretching, u = G x, every pair's u_ab·x_ab is what the
  // gradients explain, so the artificial viscosity puts no force on a; on random velocities it keeps
  // nearly all its force (the gradients of a noise field explain little of its pairs' jumps).
  Lattice l(9);
  Mat<2> G;
  G << 0.3, 40.0, 0.0, -0.3;
  for (std::size_t i = 0; i < l.p.size(); ++i) l.p.u[i] = G * l.p.x[i];
  const std::size_t a = l.middle;
  pairs::Dissipation d{0.01 * 1.44 * dx * dx, 1.2 * dx, 300.0, 0.1, 0.0, true, true};
  auto force = [&](const std::vector<Mat<2>>& grad, bool reconstruct) {
    d.reconstruct = reconstruct;
    std::array<double, 2> acc{};
    double scale = 0.0;
    for (auto q = l.nbr.begin(a); q < l.nbr.end(a); ++q) {
      const auto nb = l.neighbour(q, a);
      const double resolved = reconstruct ? pairs::resolved_ux<2>(nb.x_ab, grad[a], grad[l.nbr.j(q)]) : 0.0;
      std::array<double, 2> f{};
      pairs::add_force<2, false, true>(f, nb, [](int, int) { return 0.0; }, 0.0, 1.0 / rho0, rho0, rho0, resolved, d);
      acc[0] += f[0], acc[1] += f[1], scale += std::hypot(f[0], f[1]);
    }
    return std::array<double, 2>{std::hypot(acc[0], acc[1]), scale};
  };
  const std::vector<Mat<2>> exact(l.p.size(), G);
  const auto plain = force(exact, false), linear = force(exact, true);
  REQUIRE(plain[1] > 0.0);
  CHECK(linear[1] < 1e-12 * plain[1]);  // no pair force at all
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (std::size_t i = 0; i < l.p.size(); ++i) l.p.u[i] = Vec<2>(U(rng), U(rng));
  std::vector<Mat<2>> noisy(l.p.size());
  for (auto& g : noisy) g << U(rng) / dx, U(rng) / dx, U(rng) / dx, U(rng) / dx;
  const auto plain_noise = force(noisy, false), linear_noise = force(noisy, true);
  INFO("noise: pair forces' sum " << linear_noise[1] << " against " << plain_noise[1] << " without the reconstruction");
  CHECK(linear_noise[1] > 0.5 * plain_noise[1]);
}
