// 3D slip surfaces (gransph slip, analysis/slip/volume.hpp): a synthetic block whose plastic
// strain steps across a known inclined plane, on an inclined bed.
#include "scenes.hpp"

#include "analysis/pvd.hpp"
#include "analysis/slip/slip.hpp"
#include "analysis/slip/volume.hpp"
#include "reference/analytic.hpp"

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include <omp.h>

#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;
using namespace gransph::analysis;
using namespace gransph::render::testing;
using gransph::reference::degree;

namespace {

// A block W × H × D (along the bed, normal to it, across) at Δx = 4 mm (37 500 particles) on a
// bed inclined at 10°. The plane: it meets the bed at x = 0.12 m on the block's mid-line
// z = D/2, dips 55° to the bed towards 20° from +x (towards +z) in the bed's plane; ε̄_p = 1
// behind it (the side of the back wall), 0 in front.
constexpr double W = 0.2, H = 0.1, D = 0.12, DX = 0.004, h = 1.2 * DX, incline = 10;
constexpr int NX = 50, NY = 25, NZ = 30;
constexpr double dip_to_bed = 55, azimuth = 20;
const std::array<double, 3> P{0.12, 0, D / 2};
const std::array<double, 3> normal{std::sin(dip_to_bed * degree) * std::cos(azimuth * degree), std::cos(dip_to_bed * degree),
                                   std::sin(dip_to_bed * degree) * std::sin(azimuth * degree)};  // upward, bed frame
double distance(const std::array<double, 3>& x) {  // signed, bed frame
  return (x[0] - P[0]) * normal[0] + (x[1] - P[1]) * normal[1] + (x[2] - P[2]) * normal[2];
}

// Bed frame → world: the rotation the solver's frames are written with (io/vtu_writer), written
// out here rather than taken from the code under test: x_w = c s + s n, y_w = −s s + c n.
std::array<double, 3> world(const std::array<double, 3>& b) {
  const double c = std::cos(incline * degree), s = std::sin(incline * degree);
  return {c * b[0] + s * b[1], -s * b[0] + c * b[1], b[2]};
}
std::array<double, 3> bed(const std::array<double, 3>& w) {
  const double c = std::cos(incline * degree), s = std::sin(incline * degree);
  return {c * w[0] - s * w[1], s * w[0] + c * w[1], w[2]};
}

// The block on three layers of bed particles, the strain stepping across the plane when `step`;
// the part behind it moved 10 mm (so its boundary is also the dead zone's).
gransph::render::synthetic::Particles block(bool step) {
  gransph::render::synthetic::Particles p;
  p.dimension = 3, p.inclination = incline;
  auto add = [&](const std::array<double, 3>& b, int kind, double strain, double moved) {
    const auto w = world(b);
    p.add(w[0], w[1], w[2], kind, strain, 0);
    p.displacement.push_back({moved, 0, 0});
  };
  for (int j = 0; j < 3; ++j)
    for (int k = 0; k < NZ; ++k)
      for (int i = -3; i < NX + 10; ++i) add({(i + 0.5) * DX, -(j + 0.5) * DX, (k + 0.5) * DX}, 1, 0, 0);
  for (int k = 0; k < NZ; ++k)
    for (int j = 0; j < NY; ++j)
      for (int i = 0; i < NX; ++i) {
        const std::array<double, 3> b{(i + 0.5) * DX, (j + 0.5) * DX, (k + 0.5) * DX};
        const bool behind = step && distance(b) < 0;
        add(b, 0, behind ? 1.0 : 0.0, behind ? 0.01 : 0.0);
      }
  return p;
}

// The tolerance on the dip: the iso-surface points sit within about a grid step (Δx) of the
// step's face, itself a staircase of the lattice (particles are in or out by their centres,
// ±Δx/2); over the fitted extent L (2h left out at every face: (H − 4h)/sin 55° ≈ 0.099 m down
// the dip, D − 4h ≈ 0.10 m along the strike) a systematic tilt of that size turns the plane by at
// most atan(Δx / L) ≈ 2.3°. The dip direction turns by that over sin(dip) of the normal's
// horizontal part.
const double dip_tolerance = std::atan(DX / ((H - 4 * h) / std::sin(dip_to_bed * degree))) / degree;

std::string read_text(const fs::path& f) {
  std::ifstream in(f);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The slip VTP of the stepped block: every triangle on the plane and inside the block, none along
// its free faces (the cells with a corner out of the material are masked out); both kinds there
// (the moved part's boundary is the plane too). Returns the plastic-strain surface's area.
double check_surface(const fs::path& vtp) {
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(vtp.c_str());
  reader->Update();
  REQUIRE(reader->GetErrorCode() == 0);
  vtkPolyData* surface = reader->GetOutput();
  vtkDataArray* kind = surface->GetCellData()->GetArray("kind");
  REQUIRE(kind);
  REQUIRE(surface->GetNumberOfPolys() > 0);
  int kinds[2] = {0, 0};
  vtkNew<vtkIdList> ids;
  double area = 0;
  for (vtkIdType c = 0; c < surface->GetNumberOfCells(); ++c) {
    kinds[kind->GetComponent(c, 0) == 0 ? 0 : 1]++;
    surface->GetCellPoints(c, ids);
    REQUIRE(ids->GetNumberOfIds() == 3);
    std::array<double, 3> x[3];
    for (int q = 0; q < 3; ++q) {
      surface->GetPoint(ids->GetId(q), x[q].data());
      const auto b = bed(x[q]);
      CHECK(std::abs(distance(b)) < DX);
      CHECK((b[0] > 0 && b[0] < W && b[1] > 0 && b[1] < H && b[2] > 0 && b[2] < D));
    }
    if (kind->GetComponent(c, 0) != 0) continue;
    double u[3], v[3];
    for (int a = 0; a < 3; ++a) u[a] = x[1][a] - x[0][a], v[a] = x[2][a] - x[0][a];
    area += 0.5 * std::sqrt(std::pow(u[1] * v[2] - u[2] * v[1], 2) + std::pow(u[2] * v[0] - u[0] * v[2], 2) +
                            std::pow(u[0] * v[1] - u[1] * v[0], 2));
  }
  CHECK(kinds[0] > 0);
  CHECK(kinds[1] > 0);
  return area;
}

}  // namespace

TEST_CASE("3D: plastic strain stepping across a known plane gives its dip, dip direction and depth", "[slip][3d]") {
  TempDir tmp;
  gransph::render::synthetic::write_series(tmp.path, "block", {block(false), block(true)}, 0.05, DX);
  std::ofstream(tmp.path / "run.json") << "{\"status\": \"completed\", \"case\": {\"material\": {\"friction_angle\": 20}}}\n";
  SlipOptions o;
  o.out_dir = tmp.path.string();
  o.threshold = 0.5;  // the step's middle: by the kernel's symmetry, the iso-surface is the plane itself
  o.quiet = true;
  const SlipSummary s = extract_slip_surfaces(o);
  CHECK(s.three_d);
  CHECK(s.frames == 2);
  REQUIRE(s.onset.found);
  CHECK(s.onset.frame == 1);
  // The expected figures from the plane's normal turned into the world frame.
  const auto nw = world(normal);
  const double dip = std::acos(nw[1]) / degree, direction = std::atan2(nw[2], nw[0]) / degree;
  INFO("dip " << s.onset.angle << " (expected " << dip << "), to the bed " << s.onset.angle_to_bed << ", towards "
              << s.onset.dip_direction << " (expected " << direction << "), depth " << s.onset.depth << ", bed_x "
              << s.onset.bed_x << ", rms " << s.onset.rms_distance << ", " << s.onset.points << " points; tolerance "
              << dip_tolerance);
  CHECK(s.onset.angle_to_bed == Approx(dip_to_bed).margin(dip_tolerance));
  CHECK(s.onset.angle == Approx(dip).margin(dip_tolerance));
  CHECK(s.onset.dip_direction == Approx(direction).margin(dip_tolerance / std::sin(dip * degree)));
  // The face runs from the free surface (y = H) to the bed (y = 0): its deepest point is on the
  // grid's lowest cells in the material (at most a step above the lowest particles, Δx/2 above
  // the bed), the free surface found within Δx/2 of y = H.
  CHECK(s.onset.depth == Approx(H).margin(DX));
  // The face is a plane: its points lie within the staircase (±Δx/2) of the fitted one.
  CHECK(s.onset.rms_distance < DX / 2);
  // Where the plane meets the bed at the points' mean z, which is within D/4 of the mid-line
  // (the points are cut off symmetrically but for the strike's 20°): on the trace x = 0.12 − tan 20° (z − D/2).
  CHECK(std::abs(s.onset.bed_x - P[0]) < std::tan(azimuth * degree) * D / 4 + DX);
  CHECK(s.onset.points > 500);

  const std::string json = read_text(tmp.path / "run.json");
  CHECK(json.find("\"dip_direction_deg\"") != std::string::npos);
  CHECK(json.find("\"status\": \"completed\"") != std::string::npos);
  const Pvd pvd = read_pvd(tmp.path / "block_slip.pvd");
  REQUIRE(pvd.frames.size() == 2);
  CHECK(pvd.frames[1].file == tmp.path / "slip/block_slip_000001.vtp");
  CHECK_FALSE(fs::exists(tmp.path / "slip/block_slip_000001.csv"));  // 3D: the VTP only

  const double area = check_surface(pvd.frames[1].file);
  // The plane's section of the block is (H / sin 55°) × (D / cos 20°) ≈ 0.0156 m², less the
  // masked cells along its edges (about a step at each face).
  INFO("area " << area << " m^2");
  CHECK(area > 0.6 * (H / std::sin(dip_to_bed * degree)) * D);
  CHECK(area < 1.2 * (H / std::sin(dip_to_bed * degree)) * D / std::cos(azimuth * degree));
  for (const auto& e : fs::directory_iterator(tmp.path / "slip")) CHECK(e.path().string().find(".tmp") == std::string::npos);
}

namespace {
// The block's material particles as the extraction's own (bed frame), ε̄_p from `strain`.
template <class Strain>
slip::Particles3 block_particles(Strain strain) {
  slip::Particles3 p;
  p.spacing = DX, p.smoothing_length = h;
  for (int k = 0; k < NZ; ++k)
    for (int j = 0; j < NY; ++j)
      for (int i = 0; i < NX; ++i) {
        const std::array<double, 3> b{(i + 0.5) * DX, (j + 0.5) * DX, (k + 0.5) * DX};
        p.x.push_back(b);
        p.plastic_strain.push_back(strain(b));
        p.displacement.push_back(0);
      }
  return p;
}
}  // namespace

TEST_CASE("3D: a step that stops short of the free surface does not cross the block", "[slip][3d]") {
  const auto p = block_particles([](const std::array<double, 3>& b) { return distance(b) < 0 && b[1] < H / 2 ? 1.0 : 0.0; });
  const slip::Volume v = slip::interpolate(p);
  const auto surface = slip::iso_surface(v, v.plastic_strain, 0.5);
  CHECK(surface->GetNumberOfPolys() > 0);
  CHECK_FALSE(slip::crossing_band(v, p, surface, 0.5));
  // The same step up to the free surface crosses.
  const auto q = block_particles([](const std::array<double, 3>& b) { return distance(b) < 0 ? 1.0 : 0.0; });
  const slip::Volume w = slip::interpolate(q);
  CHECK(slip::crossing_band(w, q, slip::iso_surface(w, w.plastic_strain, 0.5), 0.5));
}

TEST_CASE("3D: the grid is the same bit for bit on 1 and 2 threads, its nodes on the lattice", "[slip][3d]") {
  const auto p = block_particles([](const std::array<double, 3>& b) { return distance(b) < 0 ? 1.0 : 0.0; });
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const slip::Volume one = slip::interpolate(p);
  omp_set_num_threads(2);
  const slip::Volume two = slip::interpolate(p);
  omp_set_num_threads(threads);
  CHECK(one.colour == two.colour);
  CHECK(one.plastic_strain == two.plastic_strain);
  CHECK(one.step == DX);
  // A node on the first particle, Δx·ceil(2h/Δx) in from the grid's corner; the colour function
  // inside the block is 1 (a cubic lattice's sum of Δx³ W, within 2 %), ½ at the free surface.
  CHECK(one.node(3, 3, 3)[0] == Approx(DX / 2));
  const int mid[3] = {3 + NX / 4, 3 + NY / 2, 3 + NZ / 2};
  CHECK(one.colour[one.index(mid[0], mid[1], mid[2])] == Approx(1.0).margin(0.02));
  CHECK(one.inside(mid[0], 3 + NY - 1, mid[2]));    // the top layer of particles
  CHECK_FALSE(one.inside(mid[0], 3 + NY, mid[2]));  // Δx above it
}

TEST_CASE("3D plane fit: parallel sheets about their own centroids; a bent ribbon is fitted across, not by its own plane",
          "[slip][3d]") {
  // Two parallel sheets 8 mm apart, cut off differently: one normal, as fit_line's two edges.
  std::vector<slip::Point3> pts;
  std::vector<int> sheet;
  const std::array<double, 3> n{0.6, 0.8, 0};
  for (int s = 0; s < 2; ++s)
    for (int a = 0; a < 10 + 5 * s; ++a)
      for (int b = 0; b < 10; ++b) {
        const double u = 0.01 * a, w = 0.01 * b, off = 0.008 * s;  // along (0.8, −0.6, 0) and z
        pts.push_back({0.8 * u + n[0] * off, -0.6 * u + n[1] * off, w});
        sheet.push_back(s);
      }
  const slip::PlaneFit fit = slip::fit_plane(pts, &sheet);
  for (int a = 0; a < 3; ++a) CHECK(fit.normal[a] == Approx(n[a]).margin(1e-9));
  CHECK(fit.rms == Approx(0).margin(1e-12));
  // A ribbon 2 cm across (z) bent like a "<" in x–y, 10 cm each way: its least spread is across,
  // but its triangles face the x–y plane.
  pts.clear();
  for (int a = -10; a <= 10; ++a)
    for (int b = 0; b < 3; ++b) pts.push_back({0.5 * std::abs(a) * 0.01, 0.01 * a, 0.01 * b});
  CHECK(std::abs(slip::fit_plane(pts).normal[2]) == Approx(1).margin(1e-9));
  // Σ A n nᵀ of its two facets, normals (1, ∓0.5, 0)/|·|, equal areas.
  const double m = 1 / (1 + 0.25);
  const std::array<double, 9> faces{2 * m, 0, 0, 0, 2 * 0.25 * m, 0, 0, 0, 0};
  const slip::PlaneFit across = slip::fit_plane(pts, nullptr, &faces);
  CHECK(std::abs(across.normal[2]) < 1e-9);
  CHECK(std::abs(across.normal[0]) == Approx(1).margin(1e-9));  // the chord's plane x = const
}

// The cost on a large frame (hidden: `gransph_render_tests "[cost]"`): a block of nx × ny × nz
// particles (default 200 × 50 × 100 = 10⁶; GRANSPH_SLIP_COST_N = n gives 2n × n/2 × n) with the
// step across the plane; the grid, the two iso-surfaces and the crossing band timed apart.
TEST_CASE("3D slip surfaces: the cost of a frame of 10^6 particles", "[.][cost][slip][3d]") {
  const char* env = std::getenv("GRANSPH_SLIP_COST_N");
  const int n = env ? std::atoi(env) : 100;
  slip::Particles3 p;
  p.spacing = DX, p.smoothing_length = h;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n / 2; ++j)
      for (int i = 0; i < 2 * n; ++i) {
        const std::array<double, 3> b{(i + 0.5) * DX, (j + 0.5) * DX, (k + 0.5) * DX};
        p.x.push_back(b);
        p.plastic_strain.push_back((b[0] - n * DX) * normal[0] + b[1] * normal[1] + (b[2] - n * DX / 2) * normal[2] < 0);
        p.displacement.push_back(0);
      }
  using clock = std::chrono::steady_clock;
  auto seconds = [](clock::time_point a) { return std::chrono::duration<double>(clock::now() - a).count(); };
  auto t = clock::now();
  const slip::Volume v = slip::interpolate(p);
  const double grid = seconds(t);
  t = clock::now();
  const auto surface = slip::iso_surface(v, v.plastic_strain, 0.5);
  const auto dead = slip::iso_surface(v, v.displacement, 0.005);
  const double contour = seconds(t);
  t = clock::now();
  const auto plane = slip::crossing_band(v, p, surface, 0.5);
  const double band = seconds(t);
  WARN(p.x.size() << " particles, " << omp_get_max_threads() << " threads: grid " << v.n[0] << " × " << v.n[1] << " × "
                  << v.n[2] << " nodes (" << 3 * 8 * v.colour.size() / 1e6 << " MB) in " << grid << " s; two iso-surfaces ("
                  << surface->GetNumberOfPolys() << " triangles) in " << contour << " s; crossing band in " << band << " s");
  REQUIRE(plane);
  CHECK(plane->angle_to_bed == Approx(dip_to_bed).margin(dip_tolerance));
}
