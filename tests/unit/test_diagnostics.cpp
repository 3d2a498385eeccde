// Front position, runout, heights, at-rest speed, stress-free fraction and deposit profile on
// particle sets with known answers.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>

#include "diagnostics/diagnostics.hpp"

using namespace gransph;

namespace {
// The sets below lie in the frame of a straight bed: along it x, above it y.
const Bed flat = Bed::straight(0.0, 1.0);

Particles<2> block(int nx, int ny, double dx, double x_offset = 0.0) {
  Particles<2> p;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      p.add(Vec<2>(x_offset + (i + 0.5) * dx, (j + 0.5) * dx), dx * dx, 1.0, Tensor3::Zero(), Kind::material);
  return p;
}
}  // namespace

TEST_CASE("front, heights and profile of a block", "[diagnostics]") {
  const double dx = 0.01, gap = 0.024;
  Particles<2> p = block(20, 10, dx);  // 0.2 × 0.1
  CHECK(front_position(p, flat, dx, gap) == Approx(0.2));
  const FrameDiagnostics d = measure(p, flat, 0.5, dx, gap, 0.2, {});
  CHECK(d.runout == Approx(0.0).margin(1e-15));
  CHECK(d.max_height == Approx(0.1));
  CHECK(d.kinetic_energy == 0.0);
}

TEST_CASE("particles that left the bulk do not count for the front", "[diagnostics]") {
  const double dx = 0.01, gap = 0.024;
  Particles<2> p = block(20, 10, dx);
  p.add(Vec<2>(0.25, 0.005), 1.0, 1.0, Tensor3::Zero(), Kind::material);  // 5 cm ahead: detached
  p.add(Vec<2>(0.215, 0.005), 1.0, 1.0, Tensor3::Zero(), Kind::material); // 2 cm ahead: still in
  CHECK(front_position(p, flat, dx, gap) == Approx(0.215 + 0.005));
  // A mass that slid away from the back wall, leaving a few particles there: the bulk is the
  // larger group.
  Particles<2> q = block(20, 5, dx, 0.5);
  q.add(Vec<2>(0.005, 0.005), 1.0, 1.0, Tensor3::Zero(), Kind::material);
  CHECK(front_position(q, flat, dx, gap) == Approx(0.7));
}

TEST_CASE("kinetic energy and speeds", "[diagnostics]") {
  Particles<2> p = block(2, 1, 0.01);
  p.mass = {2.0, 2.0};
  p.u[0] = Vec<2>(3.0, 4.0);
  const FrameDiagnostics d = measure(p, flat, 0.0, 0.01, 0.024, 0.02, {});
  CHECK(d.kinetic_energy == Approx(0.5 * 2.0 * 25.0));
  CHECK(d.max_speed == Approx(5.0));
  CHECK(d.bulk_max_speed == Approx(5.0));
}

TEST_CASE("the at-rest speed is the largest speed of the bulk", "[diagnostics]") {
  const double dx = 0.01, gap = 0.024;
  Particles<2> p = block(20, 10, dx, 0.1);
  for (auto& u : p.u) u = Vec<2>(0.001, 0.0);  // creeping at 1 mm/s
  p.add(Vec<2>(0.5, 0.005), 1.0, 1.0, Tensor3::Zero(), Kind::material);    // thrown ahead, rolling
  p.add(Vec<2>(0.005, 0.005), 1.0, 1.0, Tensor3::Zero(), Kind::material);  // left at the back wall
  p.u[p.n_material - 2] = Vec<2>(0.3, 0.0);
  p.u[p.n_material - 1] = Vec<2>(0.0, -0.2);
  FrameDiagnostics d = measure(p, flat, 0.0, dx, gap, 0.3, {});
  CHECK(d.max_speed == Approx(0.3));
  CHECK(d.bulk_max_speed == Approx(0.001));  // neither outlier counts
  // One particle of the bulk still moving keeps it from rest, wherever it is (here: its front).
  p.u[19] = Vec<2>(0.02, 0.0);
  REQUIRE(p.x[19].x() == Approx(0.295));
  d = measure(p, flat, 0.0, dx, gap, 0.3, {});
  CHECK(d.bulk_max_speed == Approx(0.02));
}

TEST_CASE("the stress-free fraction counts flowing particles the tension cut-off left without stress",
          "[diagnostics]") {
  const double dx = 0.01, gap = 0.024;
  for (const double cohesion : {0.0, 500.0}) {
    INFO("c = " << cohesion << " Pa");
    const DruckerPrager m = DruckerPrager::from_parameters(1e6, 0.3, 30.0, 0.0, cohesion);
    const StressFreeTest t = stress_free_test(Material(m), 0.01);
    // The state the cut-off leaves: a tensile stress through tension_crack and return_to_yield
    // (as update_stress applies them), at the apex only to round-off.
    Tensor3 cut = Tensor3::Zero();
    cut.diagonal() << 3234.5678, 1345.6, 798.7654321;  // beyond the apex for both c
    cut(0, 1) = cut(1, 0) = 321.0;
    tension_crack(m, cut);
    return_to_yield(m, cut);
    REQUIRE(is_stress_free(t, cut, 1000.0));
    Tensor3 loaded = -300.0 * Tensor3::Identity();  // ρ g h at the base of a 2 cm layer
    REQUIRE_FALSE(is_stress_free(t, loaded, 1000.0));
    // Barely loaded: 0.1 Pa of compression below the apex is load, not round-off.
    const Tensor3 apex = (m.kappa / m.alpha_phi / 3.0) * Tensor3::Identity();
    REQUIRE_FALSE(is_stress_free(t, apex - 0.1 / 3.0 * Tensor3::Identity(), 1000.0));

    Particles<2> p = block(10, 1, dx);
    for (std::size_t a = 0; a < 10; ++a) p.sigma[a] = loaded;
    for (std::size_t a = 0; a < 8; ++a) p.u[a] = Vec<2>(0.1, 0.0);  // 8 flowing
    p.sigma[0] = p.sigma[1] = p.sigma[2] = cut;                  // 3 of them stress-free
    p.sigma[9] = cut;                                            // stress-free but at rest: not counted
    p.u[8] = Vec<2>(0.005, 0.0);                                    // below the flowing speed
    const FrameDiagnostics d = measure(p, flat, 0.0, dx, gap, 0.1, t);
    CHECK(d.stress_free_fraction == Approx(3.0 / 8.0));
  }
  // Nothing flows: undefined, not zero.
  const Material m(DruckerPrager::from_parameters(1e6, 0.3, 30.0, 0.0, 0.0));
  CHECK(std::isnan(measure(block(4, 4, dx), flat, 0.0, dx, gap, 0.04, stress_free_test(m, 0.01)).stress_free_fraction));
}

namespace {
// Least-squares line through the profile points with a ≤ x ≤ b: {slope, intercept, largest residual}.
std::array<double, 3> line_fit(const std::vector<ProfilePoint>& prof, double a, double b) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto& q : prof)
    if (q.x >= a && q.x <= b) n += 1, sx += q.x, sy += q.height, sxx += q.x * q.x, sxy += q.x * q.height;
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx), icpt = (sy - slope * sx) / n;
  double worst = 0;
  for (const auto& q : prof)
    if (q.x >= a && q.x <= b) worst = std::max(worst, std::abs(q.height - (icpt + slope * q.x)));
  return {slope, icpt, worst};
}
}  // namespace

TEST_CASE("the deposit profile of a rectangle is flat at its height", "[diagnostics]") {
  const double dx = 0.01, gap = 0.024;
  for (const KernelType type : {KernelType::cubic_spline, KernelType::wendland_c2}) {
    INFO(to_string(type));
    const Kernel W(type, 1.2 * dx, 2);
    const Particles<2> p = block(20, 10, dx);  // 0.2 × 0.1 against the back wall
    const auto prof = deposit_profile(p, flat, W, dx, gap);
    REQUIRE(prof.size() > 40);
    CHECK(prof.front().x == 0.0);
    CHECK(prof[1].x == Approx(0.5 * dx));
    // Flat from the back wall (a wall, not a free surface) to where the kernel reaches the free
    // front face; nothing beyond the front's kernel support.
    for (const auto& q : prof) {
      INFO("x = " << q.x);
      if (q.x <= 0.2 - W.support()) CHECK(std::abs(q.height - 0.1) <= 0.25 * dx);
      if (q.x > 0.2 + W.support() - 1e-12) CHECK(q.height == 0.0);
      CHECK(q.height <= 0.1 + 0.25 * dx);
    }
    // A layer one particle thick on the bed has its top at Δx.
    const auto thin = deposit_profile(block(20, 1, dx), flat, W, dx, gap);
    for (const auto& q : thin)
      if (q.x <= 0.2 - W.support()) CHECK(std::abs(q.height - dx) <= 0.25 * dx);
  }
}

TEST_CASE("the deposit profile of a triangle is a straight line", "[diagnostics]") {
  const double dx = 0.01, gap = 0.024;
  const Kernel W(KernelType::cubic_spline, 1.2 * dx, 2);
  for (const int run : {1, 2}) {  // a staircase of 20 columns rising one particle per `run` columns
    INFO("slope 1:" << run);
    const double L = 0.2, H = 0.2 / run;
    Particles<2> p;
    for (int i = 0; i < 20; ++i)
      for (int j = 0; j < 20 / run - i / run; ++j)
        p.add(Vec<2>((i + 0.5) * dx, (j + 0.5) * dx), dx * dx, 1.0, Tensor3::Zero(), Kind::material);
    const auto prof = deposit_profile(p, flat, W, dx, gap);
    const auto [slope, icpt, worst] = line_fit(prof, 0.1 * L, 0.8 * L);
    CHECK(slope == Approx(-H / L).epsilon(0.05));
    CHECK(worst <= 0.25 * dx);  // straight: the steps are smoothed out
    CHECK(std::abs(icpt - H) <= dx);
  }
}

TEST_CASE("a cylinder's front is the bulk's largest distance from its axis", "[diagnostics]") {
  // A disc of particles of radius R about (x_a, z_a) and one particle thrown far ahead: the front
  // is R + Δx/2 measured radially, and the thrown one (beyond a gap of the support) does not count.
  Particles<3> p;
  const double dx = 0.01, R = 0.1, xa = 0.3, za = 0.2;
  for (int i = -12; i <= 12; ++i)
    for (int k = -12; k <= 12; ++k)
      if (std::hypot(i * dx, k * dx) <= R + 1e-12)
        p.add(Vec<3>(xa + i * dx, 0.5 * dx, za + k * dx), 1.0, 1.0, Tensor3::Zero(), Kind::material);
  p.add(Vec<3>(xa, 0.5 * dx, za + 3 * R), 1.0, 1.0, Tensor3::Zero(), Kind::material);
  FrontGeometry g;
  g.radial = true, g.x_axis = xa, g.z_axis = za;
  CHECK(front_position(p, flat, dx, 2.4 * dx, g) == Approx(R + 0.5 * dx));
  // Along x (no axis) the same particles reach x_a + R.
  CHECK(front_position(p, flat, dx, 2.4 * dx) == Approx(xa + R + 0.5 * dx));
}

TEST_CASE("a frame measured in parts (MPI ranks) gives the whole set's figures to the bit", "[diagnostics]") {
  // A block, a group left at the back wall and a detached particle ahead, with varied speeds and
  // stresses; split into three parts by a pattern that interleaves along the bed (as a radial front
  // on slabs does), then measured part by part and combined as write_frame_over_ranks does.
  const double dx = 0.01, gap = 0.024;
  Particles<2> p = block(20, 6, dx, 0.3);
  for (int k = 0; k < 3; ++k) p.add(Vec<2>(0.005 + k * dx, 0.005), dx * dx, 1.0, Tensor3::Zero(), Kind::material);
  p.add(Vec<2>(0.6, 0.005), dx * dx, 1.0, Tensor3::Zero(), Kind::material);
  for (std::size_t a = 0; a < p.n_material; ++a) {
    p.u[a] = Vec<2>(0.1 + 0.37 * std::sin(1.3 * a), 0.05 * std::cos(0.7 * a));
    if (a % 3) p.sigma[a] = -100.0 * Tensor3::Identity();  // the others stress-free
  }
  const StressFreeTest sf = stress_free_test(Material(DruckerPrager::from_parameters(1e3, 0.3, 30.0, 0.0, 0.0)), 0.01);
  const FrameDiagnostics whole = measure(p, flat, 0.3, dx, gap, 0.2, sf);
  std::array<Particles<2>, 3> parts;
  for (std::size_t a = 0; a < p.n_material; ++a)
    parts[(a * 7) % 3].add(p.x[a], p.mass[a], p.rho[a], p.sigma[a], Kind::material), parts[(a * 7) % 3].u.back() = p.u[a];
  std::vector<BulkRun> runs;
  for (const auto& q : parts) for (const BulkRun& r : bulk_runs(q, flat, gap)) runs.push_back(r);
  const BulkExtent bulk = bulk_of(runs, gap);
  CHECK(bulk.begin == 0.305);
  CHECK(bulk.end == Approx(0.495));
  FramePartial all;
  for (const auto& q : parts) {
    const FramePartial f = frame_partial(q, flat, bulk, dx, sf);
    all.kinetic_energy += f.kinetic_energy, all.flowing += f.flowing, all.flowing_stress_free += f.flowing_stress_free;
    all.max_speed2 = std::max(all.max_speed2, f.max_speed2), all.bulk_max_speed2 = std::max(all.bulk_max_speed2, f.bulk_max_speed2);
    all.max_height = std::max(all.max_height, f.max_height);
  }
  const FrameDiagnostics split = frame_diagnostics(all, bulk, flat, 0.3, dx, 0.2);
  CHECK(split.front_position == whole.front_position);
  CHECK(split.kinetic_energy == whole.kinetic_energy);  // exact: fixed point, in any order
  CHECK(split.max_speed == whole.max_speed);
  CHECK(split.bulk_max_speed == whole.bulk_max_speed);
  CHECK(split.max_height == whole.max_height);
  CHECK(split.stress_free_fraction == whole.stress_free_fraction);
  CHECK(whole.stress_free_fraction == Approx(1.0 / 3.0).margin(0.02));
  CHECK(whole.kinetic_energy > 0.0);
}

namespace {
// The deposit profile as it was evaluated before it was reduced over the ranks (diagnostics.hpp):
// the colour function summed in doubles over every source within the support in x, each column
// from above the highest source down. The reference for the fixed-point, cell-binned version.
template <int Dim>
std::vector<ProfilePoint> direct_profile(const Particles<Dim>& p, const Kernel& W, double dx, double end) {
  const double support = W.support(), step_x = 0.5 * dx, step_y = 0.125 * dx;
  double z_c = 0.0;
  for (std::size_t a = 0; a < p.n_material; ++a) z_c += p.x[a][Dim - 1] / static_cast<double>(p.n_material);
  std::vector<std::array<double, 4>> src;  // x, y, dz, V
  double y_top = 0.0;
  for (std::size_t a = 0; a < p.n_material; ++a) {
    const double x = p.x[a].x(), y = p.x[a].y(), dz = Dim == 3 ? p.x[a][Dim - 1] - z_c : 0.0;
    if (x > end || x < 0.0 || std::abs(dz) >= support) continue;
    y_top = std::max(y_top, y);
    for (const double sx : {1.0, -1.0})
      for (const double sy : {1.0, -1.0})
        if ((sx > 0 || x < support) && (sy > 0 || y < support)) src.push_back({sx * x, sy * y, dz, p.mass[a] / p.rho[a]});
  }
  const auto n_x = static_cast<std::size_t>(std::floor((end + support) / step_x)) + 1;
  const auto n_y = static_cast<long>(std::ceil((y_top + support) / step_y));
  std::vector<ProfilePoint> out(n_x);
  for (std::size_t k = 0; k < n_x; ++k) {
    const double x = static_cast<double>(k) * step_x;
    auto c = [&](double y) {
      double sum = 0.0;
      for (const auto& b : src)
        if (b[0] >= x - support && b[0] < x + support) sum += b[3] * W.W(std::hypot(x - b[0], y - b[1], b[2]));
      return sum;
    };
    double height = 0.0, c_above = 0.0;
    for (long j = n_y; j >= 0; --j) {
      const double y = static_cast<double>(j) * step_y, cj = c(y);
      if (cj >= 0.5) {
        height = j == n_y ? y : y + step_y * (cj - 0.5) / (cj - c_above);
        break;
      }
      c_above = cj;
    }
    out[k] = {x, height};
  }
  return out;
}
}  // namespace

TEST_CASE("the deposit profile in fixed point is the direct sum's", "[diagnostics]") {
  // A heap sloping from 0.1 m at the back wall to nothing at 0.3 m, its lattice jittered by up to
  // Δx/4 and its volumes by ±10 %, with two grains thrown up above it: the direct double sums and
  // the fixed-point ones (integers of 2⁻⁵⁶, with c ≈ 1 and ~50 terms: ~10⁻¹⁵ apart) give the same
  // profile to ~10⁻¹² of Δx; a wrong start of the scan (a column's highest source) or a cell
  // missed by the binning moves it by more than 10⁻⁴ Δx.
  const double dx = 0.005, gap = 0.012;
  std::uint64_t seed = 12345;
  auto uniform = [&] {  // in [−1, 1)
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(seed >> 11) / 4503599627370496.0 - 1.0;
  };
  for (const int dim : {2, 3}) {
    INFO("dimension " << dim);
    const Kernel W(KernelType::cubic_spline, 1.2 * dx, dim);
    Particles<3> p3;
    Particles<2> p2;
    for (int i = 0; i < 60; ++i)
      for (int j = 0; j < 20 - i / 3; ++j)
        for (int k = 0; k < (dim == 3 ? 5 : 1); ++k) {
          const double x = (i + 0.5 + 0.25 * uniform()) * dx, y = (j + 0.5 + 0.25 * uniform()) * dx;
          const double V = std::pow(dx, dim) * (1.0 + 0.1 * uniform());
          if (dim == 2) p2.add(Vec<2>(x, y), V, 1.0, Tensor3::Zero(), Kind::material);
          else p3.add(Vec<3>(x, y, (k + 0.5 + 0.25 * uniform()) * dx), V, 1.0, Tensor3::Zero(), Kind::material);
        }
    for (const double x : {0.05, 0.2}) {
      if (dim == 2) p2.add(Vec<2>(x, 0.2), std::pow(dx, dim), 1.0, Tensor3::Zero(), Kind::material);
      else p3.add(Vec<3>(x, 0.2, 2.5 * dx), std::pow(dx, dim), 1.0, Tensor3::Zero(), Kind::material);
    }
    const auto got = dim == 2 ? deposit_profile(p2, flat, W, dx, gap) : deposit_profile(p3, flat, W, dx, gap);
    const double end = dim == 2 ? front_position(p2, flat, dx, gap) - 0.5 * dx : front_position(p3, flat, dx, gap) - 0.5 * dx;
    const auto want = dim == 2 ? direct_profile(p2, W, dx, end) : direct_profile(p3, W, dx, end);
    REQUIRE(got.size() == want.size());
    double worst = 0.0;
    int inside = 0;
    for (std::size_t k = 0; k < got.size(); ++k) {
      CHECK(got[k].x == want[k].x);
      worst = std::max(worst, std::abs(got[k].height - want[k].height));
      inside += want[k].height > 0;
    }
    CHECK(inside > 100);
    CHECK(worst <= 1e-12 * dx);
  }
}
