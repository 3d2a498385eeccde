// Steady flow of a μ(I) layer down an inclined plane (cases/steady_flow_incline_mu_i.toml; docs/method.md
// §6.3 and M40): on a periodic bed a layer of depth h at μ_s < tan θ < μ₂ reaches the Bagnold profile
//   u(z) = (2/3)(I_θ/d) √(c_s g cos θ) (h^{3/2} − (h − z)^{3/2}),   I_θ = I₀ (tan θ − μ_s)/(μ₂ − tan θ),
// the solid fraction c_s = ρ/ρ_s (GDR MiDi 2004; Jop, Forterre & Pouliquen 2006): the surface speed
// within 3 %, the rms over the profile within 5 % of the surface speed. At tan θ < μ_s the layer stays at
// rest; above μ₂ no friction balances gravity and it accelerates at least at g cos θ (tan θ − μ₂).
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "case/case.hpp"
#include "material/mu_i.hpp"
#include "reference/analytic.hpp"
#include "solver/solver.hpp"

using namespace gransph;

namespace {

const std::string case_file = std::string(GRANSPH_SOURCE_DIR) + "/cases/steady_flow_incline_mu_i.toml";

Case layer(double tan_theta, double end_time) {
  return load_case(case_file, {{"bed.inclination", std::to_string(std::atan(tan_theta) / reference::degree)},
                               {"case.end_time", std::to_string(end_time)}});
}

// Per row of the lattice (bins Δx deep from the bed), the mean along-bed velocity and the mean height.
struct Row {
  double u = 0, z = 0;
  int n = 0;
};
std::vector<Row> rows_of(Solver<2>& s, double dx, int rows) {
  std::vector<Row> r(rows);
  const Particles<2>& p = s.all_particles();
  for (std::size_t a = 0; a < p.n_material; ++a) {
    const int j = std::min(rows - 1, std::max(0, static_cast<int>(std::floor(p.x[a].y() / dx))));
    r[j].u += p.u[a].x(), r[j].z += p.x[a].y(), ++r[j].n;
  }
  for (Row& row : r)
    if (row.n) row.u /= row.n, row.z /= row.n;
  return r;
}

double mean_speed(Solver<2>& s) {
  const Particles<2>& p = s.all_particles();
  double sum = 0.0;
  for (std::size_t a = 0; a < p.n_material; ++a) sum += p.u[a].x();
  return sum / static_cast<double>(p.n_material);
}

void run_to(Solver<2>& s, double t) {
  while (s.time() < t - 1e-12) s.step(std::min(s.stable_dt(), t - s.time()));
}

}  // namespace

TEST_CASE("Bagnold: a mu(I) layer on a periodic incline reaches the steady profile", "[verification][mu_i][bagnold]") {
  const double tan_theta = 0.45, t_end = 2.5;
  const Case c = layer(tan_theta, t_end);
  const MuI m = MuI::from_case(c);
  const double h = c.height, dx = c.particle_spacing, theta = std::atan(tan_theta);
  const double I_theta = m.I0 * (tan_theta - m.mu_s) / (m.mu_2 - tan_theta);
  const double c_s = c.critical_density / m.rho_s;
  auto bagnold = [&](double z) {
    z = std::min(z, h);
    return 2.0 / 3.0 * I_theta / m.d * std::sqrt(c_s * c.gravity * std::cos(theta)) *
           (std::pow(h, 1.5) - std::pow(h - z, 1.5));
  };
  const int n_rows = static_cast<int>(std::lround(h / dx));
  Solver<2> s(c);
  // Steady (the profile relaxes in h²/ν_t ≈ 0.4 s: the case file): averaged over the last 0.5 s, every 0.05 s.
  std::vector<Row> mean(n_rows);
  int samples = 0;
  double u_first = 0.0;
  for (double t = t_end - 0.5; t <= t_end + 1e-9; t += 0.05, ++samples) {
    run_to(s, t);
    if (samples == 0) u_first = mean_speed(s);
    const std::vector<Row> r = rows_of(s, dx, n_rows);
    for (int j = 0; j < n_rows; ++j) mean[j].u += r[j].u, mean[j].z += r[j].z;
  }
  double rms = 0.0;
  for (int j = 0; j < n_rows; ++j) {
    mean[j].u /= samples, mean[j].z /= samples;
    rms += std::pow(mean[j].u - bagnold(mean[j].z), 2);
    UNSCOPED_INFO("row " << j << ": z " << mean[j].z << " m, u " << mean[j].u << " m/s, Bagnold " << bagnold(mean[j].z));
  }
  rms = std::sqrt(rms / n_rows);
  const Row& top = mean[n_rows - 1];
  const double surface = bagnold(top.z);
  INFO("I_theta " << I_theta << ", surface speed " << top.u << " m/s against " << surface << ", rms " << rms
                  << " m/s (" << rms / bagnold(h) * 100 << " % of the Bagnold surface speed)");
  const double u_last = mean_speed(s);
  INFO("depth-mean speed " << u_first << " m/s at " << t_end - 0.5 << " s, " << u_last << " m/s at " << t_end << " s");
  CHECK(std::abs(u_last - u_first) < 0.01 * u_last);  // steady
  CHECK(top.u == Approx(surface).epsilon(0.03));
  CHECK(rms < 0.05 * bagnold(h));
}

TEST_CASE("Bagnold: below mu_s the periodic layer stays at rest and above mu_2 it accelerates", "[verification][mu_i][bagnold]") {
  const MuI m = MuI::from_case(layer(0.45, 0.5));
  SECTION("tan theta = mu_s - 0.05 stays at rest") {
    Solver<2> s(layer(m.mu_s - 0.05, 0.5));
    run_to(s, 0.5);
    const Particles<2>& p = s.all_particles();
    double umax = 0.0;
    for (std::size_t a = 0; a < p.n_material; ++a) umax = std::max(umax, p.u[a].norm());
    INFO("largest speed at 0.5 s: " << umax << " m/s");
    CHECK(umax < 5e-3);  // case.rest_speed
  }
  SECTION("tan theta = mu_2 + 0.05 accelerates at least at g cos theta (tan theta - mu_2)") {
    const double tan_theta = m.mu_2 + 0.05;
    const Case c = layer(tan_theta, 0.5);
    Solver<2> s(c);
    run_to(s, 0.25);
    const double u1 = mean_speed(s);
    run_to(s, 0.5);
    const double u2 = mean_speed(s);
    const double bound = c.gravity * std::cos(std::atan(tan_theta)) * (tan_theta - m.mu_2);
    INFO("mean speed " << u1 << " m/s at 0.25 s, " << u2 << " m/s at 0.5 s: " << (u2 - u1) / 0.25 << " m/s^2 against "
                       << bound);
    CHECK((u2 - u1) / 0.25 > bound);
  }
}
