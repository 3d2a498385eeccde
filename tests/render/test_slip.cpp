// Slip surfaces (gransph slip, analysis/slip): a synthetic column with a known straight band of plastic strain.
#include "scenes.hpp"

#include "analysis/pvd.hpp"
#include "analysis/slip/grid.hpp"
#include "analysis/slip/slip.hpp"
#include "reference/analytic.hpp"
#include "scene.hpp"

#include <vtkCellData.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;
using namespace gransph::render;
using namespace gransph::analysis;
using namespace gransph::render::testing;

namespace {

// The Bui column's size and its finest shipped spacing: 0.2 m × 0.1 m at Δx = 2 mm.
constexpr double W = 0.2, H = 0.1, DX = 0.002, h = 1.2 * DX;
// The band: its centre line meets the bed at x = 0.15 m and rises towards the back wall at 55°
// (Rankine's 45° + φ/2 for φ ≈ 20°), 4 Δx wide, ε̄_p = 0.5 in it and 0 elsewhere; it reaches the
// top at x = 0.15 − H / tan 55° = 0.08 m, well clear of both side faces.
constexpr double band_x = 0.15, band_deg = 55, band_width = 4 * DX;
double band_distance(double x, double y) {  // signed, normal to the centre line
  const double b = band_deg * gransph::reference::degree;
  return (x - band_x) * std::sin(b) + y * std::cos(b);
}

// The tolerance on the fitted angle: the iso-line points sit within about a grid step (Δx/2) of
// the band's edge, which is itself a staircase of the lattice (particles are in or out by their
// centres, ±Δx/2), so the points scatter by ~Δx about the true edge; over the fitted length
// L ≈ (H − 4h) / sin 55° (2h left out at the top and bottom) a systematic tilt of that size
// turns the line by at most atan(Δx / L) ≈ 1.1°.
const double angle_tolerance = std::atan(DX / ((H - 4 * h) / std::sin(band_deg * gransph::reference::degree))) / gransph::reference::degree;

// A column on three rows of bed particles; `strain` and `moved` give each material particle's
// ε̄_p and displacement (x component).
template <class Strain, class Moved>
synthetic::Particles column(Strain strain, Moved moved) {
  synthetic::Particles p;
  for (int j = 0; j < 3; ++j)
    for (int i = -3; i < static_cast<int>(std::lround(W / DX)) + 20; ++i) {
      p.add((i + 0.5) * DX, -(j + 0.5) * DX, 1, 0, 0);
      p.displacement.push_back({0, 0, 0});
    }
  for (int j = 0; j < static_cast<int>(std::lround(H / DX)); ++j)
    for (int i = 0; i < static_cast<int>(std::lround(W / DX)); ++i) {
      const double x = (i + 0.5) * DX, y = (j + 0.5) * DX;
      p.add(x, y, 0, strain(x, y), 0);
      p.displacement.push_back({moved(x, y), 0, 0});
    }
  return p;
}

double band_strain(double x, double y) { return std::abs(band_distance(x, y)) <= band_width / 2 ? 0.5 : 0.0; }

// The same column as the extraction's own particles (material only, bed frame = world here).
slip::Particles slip_particles(double (*strain)(double, double)) {
  slip::Particles p;
  p.spacing = DX, p.smoothing_length = h;
  for (int j = 0; j < static_cast<int>(std::lround(H / DX)); ++j)
    for (int i = 0; i < static_cast<int>(std::lround(W / DX)); ++i) {
      const double x = (i + 0.5) * DX, y = (j + 0.5) * DX;
      p.x.push_back({x, y});
      p.plastic_strain.push_back(strain(x, y));
      p.displacement.push_back(0);
    }
  return p;
}

std::string read_text(const fs::path& f) {
  std::ifstream in(f);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

vtkSmartPointer<vtkPolyData> read_vtp(const fs::path& f) {
  vtkNew<vtkXMLPolyDataReader> reader;
  REQUIRE(reader->CanReadFile(f.c_str()));
  reader->SetFileName(f.c_str());
  reader->Update();
  REQUIRE(reader->GetErrorCode() == 0);
  vtkSmartPointer<vtkPolyData> out = reader->GetOutput();
  return out;
}

}  // namespace

TEST_CASE("a straight band of plastic strain gives its angle, where it meets the bed and its depth", "[slip]") {
  const slip::Particles p = slip_particles(band_strain);
  const slip::Grid g = slip::interpolate(p);
  CHECK(g.step == Approx(DX / 2));
  // Inside the column the colour function is 1 and the Shepard value the particles' own.
  const int ci = static_cast<int>(std::lround((0.03 - g.x0) / g.step)), cj = static_cast<int>(std::lround((0.05 - g.y0) / g.step));
  CHECK(g.colour[static_cast<size_t>(cj * g.nx + ci)] == Approx(1.0).margin(0.02));
  CHECK(g.plastic_strain[static_cast<size_t>(cj * g.nx + ci)] == Approx(0.0).margin(1e-12));

  const auto plane = slip::crossing_band(g, p, 0.05);
  REQUIRE(plane);
  INFO("angle " << plane->angle_to_bed << " (tolerance " << angle_tolerance << "), bed_x " << plane->bed_x << ", depth "
                << plane->depth << ", rms " << plane->rms_distance << ", " << plane->points.size() << " points");
  CHECK(plane->angle_to_bed == Approx(band_deg).margin(angle_tolerance));
  // Both edges of the band are fitted, so the line is its centre line: it meets the bed within Δx.
  CHECK(plane->bed_x == Approx(band_x).margin(DX));
  // The band runs from the free surface (y = H) to the bed (y = 0): its depth is H, within Δx.
  CHECK(plane->depth == Approx(H).margin(DX));
  // Each edge is straight: its points lie within the lattice's staircase (±Δx/2) of its line.
  CHECK(plane->rms_distance < DX / 2);
  // Every iso-line point lies beside the band: within its half-width plus the kernel's reach.
  for (const auto& line : slip::iso_lines(g, g.plastic_strain, 0.05, slip::LineKind::plastic_strain))
    for (const auto& x : line.points) CHECK(std::abs(band_distance(x[0], x[1])) < band_width / 2 + 2 * h);
}

TEST_CASE("a band that stops short of the free surface does not cross the column", "[slip]") {
  const slip::Particles p = slip_particles([](double x, double y) { return y < 0.5 * H ? band_strain(x, y) : 0.0; });
  const slip::Grid g = slip::interpolate(p);
  CHECK_FALSE(slip::crossing_band(g, p, 0.05));
  CHECK_FALSE(slip::iso_lines(g, g.plastic_strain, 0.05, slip::LineKind::plastic_strain).empty());
}

TEST_CASE("a frame with no plastic strain has no slip line", "[slip]") {
  const slip::Particles p = slip_particles([](double, double) { return 0.0; });
  const slip::Grid g = slip::interpolate(p);
  CHECK(slip::iso_lines(g, g.plastic_strain, 0.05, slip::LineKind::plastic_strain).empty());
  CHECK(slip::iso_lines(g, g.displacement, 0.005, slip::LineKind::dead_zone).empty());
  CHECK_FALSE(slip::crossing_band(g, p, 0.05));
}

TEST_CASE("marching squares joins the segments of a closed iso-line into one closed polyline", "[slip]") {
  slip::Grid g;
  g.nx = g.ny = 5, g.step = 1;
  g.colour.assign(25, 1.0);
  g.plastic_strain.assign(25, 0.0);
  g.plastic_strain[12] = 1.0;  // one node up in the middle
  const auto lines = slip::iso_lines(g, g.plastic_strain, 0.5, slip::LineKind::plastic_strain);
  REQUIRE(lines.size() == 1);
  REQUIRE(lines[0].points.size() == 5);  // a diamond round node (2, 2), closed
  CHECK(lines[0].points.front() == lines[0].points.back());
  for (const auto& x : lines[0].points) CHECK(std::abs(x[0] - 2) + std::abs(x[1] - 2) == Approx(0.5));
}

TEST_CASE("gransph slip writes VTPs VTK reads back, CSVs, their pvd and the onset into run.json", "[slip]") {
  TempDir tmp;
  // Frame 0: nothing yielded or moved. Frame 1: the band, the wedge in front of it moved 10 mm.
  const auto still = column([](double, double) { return 0.0; }, [](double, double) { return 0.0; });
  const auto band = column(band_strain, [](double x, double y) { return band_distance(x, y) > 0 ? 0.01 : 0.0; });
  synthetic::write_series(tmp.path, "band", {still, band}, 0.05, DX);
  std::ofstream(tmp.path / "run.json") << "{\"status\": \"completed\", \"case\": {\"material\": {\"friction_angle\": 20}}}\n";

  SlipOptions o;
  o.out_dir = tmp.path.string();
  o.quiet = true;
  const SlipSummary s = extract_slip_surfaces(o);
  CHECK(s.frames == 2);
  CHECK(s.threshold == Approx(0.05));                    // the schema's default: no case.slip_threshold in run.json
  CHECK(s.dead_zone_displacement == Approx(0.05 * H));  // 5 % of the column's initial height
  REQUIRE(s.onset.found);
  CHECK(s.onset.frame == 1);
  CHECK(s.onset.time == Approx(0.05));
  CHECK(s.onset.angle == Approx(band_deg).margin(angle_tolerance));  // a horizontal bed
  CHECK(s.run_json_amended);
  const std::string json = read_text(tmp.path / "run.json");
  CHECK(json.find("\"slip_surface\"") != std::string::npos);
  CHECK(json.find("\"angle_deg\"") != std::string::npos);
  CHECK(json.find("\"status\": \"completed\"") != std::string::npos);  // the record kept

  const Pvd pvd = read_pvd(tmp.path / "band_slip.pvd");
  REQUIRE(pvd.frames.size() == 2);
  CHECK(pvd.frames[1].timestep == Approx(0.05));
  CHECK(pvd.frames[1].file == tmp.path / "slip/band_slip_000001.vtp");
  // The run's own pvd is still the one the renderer finds.
  CHECK(find_pvd(tmp.path) == tmp.path / "band.pvd");

  const auto none = read_vtp(tmp.path / "slip/band_slip_000000.vtp");
  CHECK(none->GetNumberOfCells() == 0);
  CHECK(read_text(tmp.path / "slip/band_slip_000000.csv") == "line_id,kind,x,y\n");

  const auto lines = read_vtp(tmp.path / "slip/band_slip_000001.vtp");
  REQUIRE(lines->GetNumberOfCells() > 0);
  vtkDataArray* kind = lines->GetCellData()->GetArray("kind");
  REQUIRE(kind);
  int plastic = 0, dead = 0;
  for (vtkIdType c = 0; c < lines->GetNumberOfCells(); ++c) (kind->GetComponent(c, 0) == 0 ? plastic : dead)++;
  CHECK(plastic >= 1);
  CHECK(dead >= 1);  // the moved wedge's boundary: the band's centre line, where the displacement steps
  for (vtkIdType i = 0; i < lines->GetNumberOfPoints(); ++i) {
    double x[3];
    lines->GetPoint(i, x);
    CHECK(x[2] == 0);
    CHECK(std::abs(band_distance(x[0], x[1])) < band_width / 2 + 2 * h);
  }
  // The CSV has a row per point of the VTP, kinds by name.
  const std::string csv = read_text(tmp.path / "slip/band_slip_000001.csv");
  CHECK(std::count(csv.begin(), csv.end(), '\n') == lines->GetNumberOfPoints() + 1);
  CHECK(csv.find(",plastic_strain,") != std::string::npos);
  CHECK(csv.find(",dead_zone,") != std::string::npos);
  // Nothing half-written left behind.
  for (const auto& e : fs::directory_iterator(tmp.path / "slip")) CHECK(e.path().string().find(".tmp") == std::string::npos);
}

TEST_CASE("gransph slip names the folder it cannot use, and takes a 3D run", "[slip]") {
  TempDir tmp;
  SlipOptions o;
  o.quiet = true;
  o.out_dir = (tmp.path / "nope").string();
  CHECK_THROWS_WITH(extract_slip_surfaces(o), Catch::Contains((tmp.path / "nope").string()) &&
                                                  Catch::Contains("no such output folder"));
  o.out_dir = tmp.path.string();
  CHECK_THROWS_WITH(extract_slip_surfaces(o), Catch::Contains("no .pvd file"));
  synthetic::write_series(tmp.path, "box", {box3d()}, 0.05, dx);
  CHECK(extract_slip_surfaces(o).three_d);  // its surfaces: test_slip3d.cpp
  CHECK(fs::exists(tmp.path / "slip/box_slip_000000.vtp"));
}

TEST_CASE("render --slip draws the slip surfaces over the particles", "[slip][render]") {
  TempDir tmp;
  const auto still = column([](double, double) { return 0.0; }, [](double, double) { return 0.0; });
  const auto band = column(band_strain, [](double, double) { return 0.0; });
  synthetic::write_series(tmp.path, "band", {still, band}, 0.05, DX);
  Options o = options_for(tmp.path, 640, 360);
  o.fields = {"plastic_strain"};
  o.slip = true;  // no band_slip.pvd yet: extracted first
  REQUIRE(run(o) == 0);
  CHECK(fs::exists(tmp.path / "band_slip.pvd"));
  auto red_pixels = [](vtkImageData* image) {
    int dims[3];
    image->GetDimensions(dims);
    long n = 0;
    for (int y = 0; y < dims[1]; ++y)
      for (int x = 0; x < dims[0]; ++x) n += distance(pixel(image, x, y), slip_plastic_rgb.data()) < 40;
    return n;
  };
  const fs::path dir = tmp.path / "png/plastic_strain_slip";
  CHECK(red_pixels(read_png(dir / "band_plastic_strain_slip_000000.png")) == 0);
  // Both edges of the band, about 0.12 m each, at ~2.7 px per mm: several hundred pixels.
  CHECK(red_pixels(read_png(dir / "band_plastic_strain_slip_000001.png")) > 300);
}
