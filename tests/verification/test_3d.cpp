// Verification in 3D (case.dimension = 3): the same checks as in 2D, on the 3D kernels, cell grid,
// builders and walls — homogeneous simple shear against the analytical curve, the geostatic
// column in a box, the rigid block on a Coulomb bed, and plane strain: a slab across a channel
// with free-slip side walls reproduces the 2D collapse.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <unistd.h>

#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include "case/case.hpp"
#include "diagnostics/diagnostics.hpp"
#include "reference/analytic.hpp"
#include "solver/run.hpp"
#include "solver/solver.hpp"

using namespace gransph;
namespace fs = std::filesystem;

namespace {
const std::string cases = std::string(GRANSPH_SOURCE_DIR) + "/cases/";

template <int Dim>
void run_to(Solver<Dim>& s, double end) {
  while (s.time() < end - 1e-15) s.step(std::min(s.stable_dt(), end - s.time()));
}

const char* box3d = R"(
[case]
name = "box3d"
dimension = 3
end_time = 0.15
[material]
density = 2000.0
youngs_modulus = 1.0e6
poisson_ratio = 0.3
friction_angle = 30.0
[column]
width = 0.03
height = 0.04
depth = 0.012
[bed]
length = 0.03
front_wall = true
side_walls = true
side_wall_condition = "free-slip"
[numerics]
particle_spacing = 0.002
)";
}  // namespace

TEST_CASE("3D kernels have unit mass and the 3D lattice of a case is what the keys say", "[verification][3d]") {
  for (auto type : {KernelType::cubic_spline, KernelType::wendland_c2}) {
    const double dx = 0.01, h = 1.3 * dx;
    const Kernel k(type, h, 3);
    double sum = 0.0;
    const int n = 4;
    for (int i = -n; i <= n; ++i)
      for (int j = -n; j <= n; ++j)
        for (int l = -n; l <= n; ++l) sum += dx * dx * dx * k.W(dx * std::sqrt(double(i * i + j * j + l * l)));
    CHECK(sum == Approx(1.0).epsilon(0.01));
  }
  const Case c = load_case_from_string(box3d, "box3d.toml");
  Solver<3> s(c);
  const auto& p = s.particles();
  CHECK(p.n_material == 15u * 20u * 6u);
  double m = 0.0;
  for (std::size_t a = 0; a < p.n_material; ++a) m += p.mass[a];
  CHECK(m == Approx(c.density * c.width * c.height * c.depth).epsilon(1e-12));
}

TEST_CASE("3D simple shear, isotropic confinement: the bilinear τ(γ) of plane strain within 1 %",
          "[verification][3d][shear]") {
  // The homogeneous field u = (γ̇ y, 0, 0) is plane strain whatever the block's depth, so the 3D
  // block must follow the same analytical curve as the 2D one (docs/method.md §5, cases/reference/README.md).
  const Case c = load_case(cases + "simple_shear.toml", {{"case.dimension", "3"}, {"column.depth", "0.01"}});
  const auto m = DruckerPrager::from_parameters(c.youngs_modulus, c.poisson_ratio, c.friction_angle, 0.0, 0.0);
  const double tau_y = reference::simple_shear_yield_isotropic(m.alpha_phi, m.kappa, c.shear_pressure);
  REQUIRE(tau_y == Approx(4804.0).epsilon(1e-3));
  Solver<3> s(c);
  for (int k = 1; k <= 20; ++k) {
    const double t = c.end_time * k / 20.0;
    run_to(s, t);
    const double gamma = c.shear_rate * s.time();
    const ShearDiagnostics d = measure_shear(s.particles(), gamma);
    const double expected = std::min(m.G * gamma, tau_y);
    INFO("gamma " << gamma << " tau " << d.shear_stress << " expected " << expected);
    CHECK(d.shear_stress == Approx(expected).epsilon(0.01));
    CHECK(d.I1 == Approx(-3.0 * c.shear_pressure).epsilon(1e-3));
    // No shear across the channel: the yz and xz components stay zero.
    double off = 0.0;
    for (std::size_t a = 0; a < s.particles().n_material; ++a)
      off = std::max({off, std::abs(s.particles().sigma[a](1, 2)), std::abs(s.particles().sigma[a](0, 2))});
    CHECK(off < 1e-6 * c.shear_pressure);
  }
}

TEST_CASE("a 3D column at rest in a box with free-slip side walls keeps the geostatic state",
          "[verification][3d][geostatic]") {
  const Case c = load_case_from_string(box3d, "box3d.toml");
  Solver<3> s(c);
  run_to(s, c.end_time);
  const auto& p = s.particles();
  const double H = c.height, rho_g = c.density * c.gravity;
  int checked = 0;
  double worst = 0.0, vmax = 0.0;
  for (std::size_t a = 0; a < p.n_material; ++a) {
    REQUIRE(p.x[a].y() > 0.0);
    REQUIRE(p.x[a].x() > 0.0);
    REQUIRE(p.x[a].x() < c.width);
    REQUIRE(p.x[a].z() > 0.0);
    REQUIRE(p.x[a].z() < c.depth);
    vmax = std::max(vmax, p.u[a].norm());
    const double depth = H - p.x0[a].y();
    if (depth < 0.2 * H || depth > 0.8 * H) continue;
    worst = std::max(worst, std::abs(p.sigma[a](1, 1) / (-rho_g * depth) - 1.0));
    ++checked;
  }
  INFO("worst relative error of σ_yy against ρ g depth: " << worst << "; largest speed " << vmax);
  CHECK(checked >= 600);
  CHECK(worst < 0.05);  // as in 2D
  CHECK(vmax < 0.01);
}

TEST_CASE("a solid 3D block on a Coulomb bed above its friction angle slides at g(sin θ − cos θ tan δ)",
          "[verification][3d][block]") {
  const Case c = load_case(cases + "validation/block_slope_35.toml",
                           {{"case.dimension", "3"}, {"column.depth", "0.016"}, {"numerics.particle_spacing", "0.004"},
                            {"bed.side_wall_condition", "free-slip"}, {"bed.length", "0.4"}});
  Solver<3> s(c);
  double st4 = 0, sdt2 = 0;
  for (int k = 2; k <= 8; ++k) {
    const double t = 0.025 * k;
    run_to(s, t);
    double mean = 0.0;
    for (std::size_t a = 0; a < s.particles().n_material; ++a) mean += s.particles().x[a].x() - s.particles().x0[a].x();
    mean /= static_cast<double>(s.particles().n_material);
    st4 += std::pow(t, 4), sdt2 += mean * t * t;
  }
  const double a = 2.0 * sdt2 / st4;
  const double exact = reference::rigid_block_acceleration(c.gravity, c.inclination, c.bed_friction_angle);
  INFO("acceleration " << a << " m/s², rigid Coulomb block " << exact << " m/s²");
  CHECK(a == Approx(exact).epsilon(0.05));  // as in 2D (the fit averages the settling bounce)
}

TEST_CASE("plane strain: a 3D slab between free-slip side walls reproduces the 2D collapse",
          "[verification][3d][plane_strain]") {
  // The default case at Δx = 5 mm, to 0.8 s (the front has nearly stopped, 0.54 m): in 2D and as a
  // slab four particles deep between free-slip walls. Deposit profiles within 2 Δx rms; the front
  // within 6 %: the front is a particle's position, and round-off grown through the flow moves it.
  // Measured on the 2D run (`gransph run`, E × (1 + 1e-9), × (1 + 1e-7)): 0.5348, 0.5368 and 0.5226 m,
  // σ ≈ 1.4 %, so the difference of two runs has σ ≈ 2 % and is held to 3σ. (At 5 mm the slab gave
  // 1.3 % before the pair formulas were written once and 4.4 % after, a rounding moved. At Δx = 1 cm,
  // 20 × 14 particles, the slab's front runs 8 % further: four rows give the front four chances at a
  // particle thrown ahead.)
  const Overrides common = {{"numerics.particle_spacing", "0.005"}, {"case.end_time", "0.8"}, {"bed.length", "0.7"}};
  Overrides three = common;
  three.push_back({"case.dimension", "3"});
  three.push_back({"column.depth", "0.02"});
  three.push_back({"bed.side_wall_condition", "free-slip"});
  const Case c2 = load_case(cases + "inclined_collapse.toml", common);
  const Case c3 = load_case(cases + "inclined_collapse.toml", three);
  Solver<2> s2(c2);
  Solver<3> s3(c3);
  run_to(s2, c2.end_time);
  run_to(s3, c3.end_time);
  const double dx = c2.particle_spacing, gap = s2.kernel().support();
  const double f2 = front_position(s2.particles(), s2.bed(), dx, gap);
  const double f3 = front_position(s3.particles(), s3.bed(), dx, gap);
  const auto p2 = deposit_profile(s2.particles(), s2.bed(), s2.kernel(), dx, gap);
  const auto p3 = deposit_profile(s3.particles(), s3.bed(), s3.kernel(), dx, gap);
  double sum2 = 0.0;
  const std::size_t n = std::min(p2.size(), p3.size());
  for (std::size_t k = 0; k < n; ++k) sum2 += std::pow(p2[k].height - p3[k].height, 2);
  const double rms = std::sqrt(sum2 / static_cast<double>(n));
  INFO("front 2D " << f2 << " m, 3D " << f3 << " m; deposit rms difference " << rms << " m");
  CHECK(f3 == Approx(f2).epsilon(0.06));
  CHECK(rms < 2.0 * dx);
}

TEST_CASE("a 3D run writes frames VTK's reader opens with the 3D arrays", "[verification][3d][vtu]") {
  const fs::path dir = fs::temp_directory_path() / ("gransph_vtu3d_" + std::to_string(::getpid()));
  Case c = load_case_from_string(box3d, "box3d.toml", {{"case.end_time", "0.004"}, {"case.output_interval", "0.002"}});
  RunOptions o;
  o.out_dir = dir, o.overwrite = true;
  const RunResult r = run_case(c, o);
  REQUIRE(r.frames == 3);
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->SetFileName((dir / "frames" / "box3d_000002.vtu").c_str());
  reader->Update();
  vtkUnstructuredGrid* g = reader->GetOutput();
  REQUIRE(g->GetNumberOfPoints() == static_cast<vtkIdType>(r.material_particles + r.boundary_particles));
  double b[6];
  g->GetBounds(b);
  CHECK(b[4] < 0.0);  // the side walls' dummy layers
  CHECK(b[5] > c.depth);
  auto* pd = g->GetPointData();
  for (auto [name, comps] : {std::pair<const char*, int>{"velocity", 3}, {"stress", 6}, {"displacement", 3},
                             {"plastic_strain", 1}, {"pressure", 1}, {"kind", 1}}) {
    INFO(name);
    REQUIRE(pd->GetArray(name) != nullptr);
    CHECK(pd->GetArray(name)->GetNumberOfComponents() == comps);
  }
  auto* dim = g->GetFieldData()->GetArray("dimension");
  REQUIRE(dim != nullptr);
  CHECK(dim->GetTuple1(0) == 3.0);
  fs::remove_all(dir);
}
