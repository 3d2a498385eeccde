// Terrain profiles: the case keys and their errors, and the dummy layers that follow a polyline
// with no gap and no overlap at its kinks.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "case/case.hpp"
#include "case/geometry.hpp"
#include "solver/solver.hpp"
#include "core/error.hpp"

using namespace gransph;
using Catch::Contains;

namespace {
std::string with_bed(const std::string& bed, const std::string& column_extra = "") {
  return R"(
[material]
density = 1500.0
youngs_modulus = 1.0e6
poisson_ratio = 0.3
friction_angle = 30.0
[column]
width = 0.1
height = 0.05
)" + column_extra + R"(
[bed]
)" + bed + R"(
[numerics]
particle_spacing = 0.005
)";
}

std::string error_of(const std::string& text) {
  try {
    load_case_from_string(text, "cases/terrain.toml");
  } catch (const CaseError& e) {
    return e.what();
  }
  return "";
}

// Every point of the band [−layers Δx, 0) under the bed (sampled every Δx/4 along it, away from
// its ends) has a dummy particle within `reach`; no two dummy particles are closer than `apart`.
struct LayerCheck {
  double max_gap = 0.0, min_apart = std::numeric_limits<double>::infinity();
};
LayerCheck check_layers(const Case& c) {
  const Bed& bed = *c.bed;
  Domain d{};
  const Particles<2> p = build_particles<2>(c, bed, d);
  const double dx = c.particle_spacing;
  std::vector<Vec<2>> dummies;
  for (std::size_t i = p.n_material; i < p.size(); ++i)
    if (bed.local(p.x[i].x(), p.x[i].y()).n < 0.0) dummies.push_back(p.x[i]);  // the bed's, not the wall's
  LayerCheck out;
  for (std::size_t i = 0; i < dummies.size(); ++i)
    for (std::size_t j = i + 1; j < dummies.size(); ++j)
      out.min_apart = std::min(out.min_apart, (dummies[i] - dummies[j]).norm());
  for (double s = 2 * dx; s < bed.length() - 2 * dx; s += 0.25 * dx)
    for (double n = -0.25 * dx; n > -d.boundary_layers * dx + 0.25 * dx; n -= 0.25 * dx) {
      const Bed::P q = bed.place(s, n);
      if (bed.local(q.x(), q.y()).n > -0.25 * dx) continue;  // inside the wedge above a convex kink
      double nearest = std::numeric_limits<double>::infinity();
      for (const auto& x : dummies) nearest = std::min(nearest, (x - Vec<2>(q.x(), q.y())).norm());
      out.max_gap = std::max(out.max_gap, nearest);
    }
  return out;
}
}  // namespace

TEST_CASE("a profile sets the bed's inclination and length; a flume adds a level run-out", "[case][terrain]") {
  const Case c = load_case_from_string(with_bed("profile = [[0, 0.3], [0.4, 0.0], [1.0, 0.0]]"), "cases/t.toml");
  // The keys keep what the file said; the Bed answers what the profile implies.
  CHECK(c.inclination == 0.0);
  CHECK(c.length == 0.0);
  const Bed& bed = *c.bed;
  CHECK(bed.frame_inclination() == Approx(36.8699));
  CHECK(bed.segments() == 2);
  CHECK(bed.length() == Approx(1.1));
  // The resolved case shows them, and reads back.
  CHECK(c.resolved["bed"]["inclination"].value_or(0.0) == bed.frame_inclination());
  CHECK(c.resolved["bed"]["length"].value_or(0.0) == bed.length());
  CHECK(to_toml(load_case_from_string(to_toml(c), "cases/t.toml")) == to_toml(c));
  // The loader built the Bed once: the solver computes on that one (and a copy of the case shares it).
  const Case copy = c;
  const Solver<2> s(copy);
  CHECK(&s.bed() == c.bed.get());
  const Case f = load_case_from_string(with_bed("inclination = 30.0\nlength = 0.5\nrunout_length = 0.8"), "cases/f.toml");
  const Bed& flume = *f.bed;
  CHECK(flume.segments() == 2);
  CHECK(flume.length() == Approx(1.3));
  CHECK(flume.frame_inclination() == Approx(30.0));
}

TEST_CASE("bad profiles get a clear error naming the key", "[case][terrain]") {
  CHECK_THAT(error_of(with_bed("profile = [[0, 0]]")), Contains("[bed] profile") && Contains("at least 2"));
  CHECK_THAT(error_of(with_bed("profile = [[0, 0], [0.5, -0.1], [0.4, -0.2]]")),
             Contains("[bed] profile") && Contains("x increasing"));
  CHECK_THAT(error_of(with_bed("profile = [[0, 0], [0.5, 0.0], [0.8, -0.6]]")),
             Contains("[bed] profile") && Contains("kink at point 2") && Contains("at most 45 deg"));
  CHECK_THAT(error_of(with_bed("profile = [[0, 0], [0.5, -0.1], [0.51, -0.1], [1, -0.1]]")),
             Contains("[bed] profile") && Contains("segment 2") && Contains("kernel support"));
  CHECK_THAT(error_of(with_bed("profile = [[0, 0], [0.05, 0.0], [1, -0.2]]")),
             Contains("[column] position") && Contains("crosses the kink"));
  CHECK_THAT(error_of(with_bed("profile = [[0, 0], [0.5, 0.0]]", "position = 0.45")),
             Contains("[column] position") && Contains("past the bed's end"));
  CHECK_THAT(error_of(with_bed("profile = [[0, 0], [\"a\", 0.0]]")), Contains("[bed] profile") && Contains("point 2"));
  CHECK_THAT(error_of(with_bed("profile = [[0, 0], [0.5, 0.1]]")), Contains("rises"));
  CHECK_THAT(error_of(with_bed("profile = [[0, 0], [0.5, 0.0]]\ninclination = 10.0")),
             Contains("[bed] inclination") && Contains("set by bed.profile"));
  CHECK_THAT(error_of(with_bed("profile = [[0, 0], [0.5, 0.0]]\nprofile_file = \"p.csv\"")),
             Contains("[bed] profile_file") && Contains("one of the two"));
  CHECK_THAT(error_of(with_bed("profile_file = \"/nonexistent/p.csv\"")),
             Contains("[bed] profile_file") && Contains("cannot read"));
  CHECK_THAT(error_of(with_bed("inclination = 50.0\nlength = 0.5\nrunout_length = 0.5")),
             Contains("[bed] runout_length") && Contains("45"));
  CHECK_THAT(error_of(with_bed("length = 0.5\nfront_wall = true", "position = 0.1")), Contains("[bed] front_wall"));
  CHECK_THAT(error_of("[case]\ndimension = 3\n" + with_bed("profile = [[0, 0], [0.5, 0.0]]\nwidth = 0.1", "depth = 0.05")),
             Contains("2D only"));
}

TEST_CASE("a profile from a CSV file: a header allowed, bad rows named by line", "[case][terrain]") {
  const std::string dir = (std::filesystem::temp_directory_path() / "gransph_terrain_csv").string();
  std::filesystem::create_directories(dir);
  {
    std::ofstream(dir + "/good.csv") << "# a comment\nx,y\n0.0,0.2\n0.5,0.0\n1.0,0.0\n";
    std::ofstream(dir + "/bad.csv") << "x,y\n0.0,0.2\n0.5;0.0\n";
  }
  const std::string good = with_bed("profile_file = \"good.csv\"");
  const Case c = load_case_from_string(good, dir + "/case.toml");
  REQUIRE(c.profile.size() == 3);
  CHECK(c.profile[1][0] == 0.5);
  CHECK_THAT(error_of(with_bed("profile_file = \"" + dir + "/bad.csv\"")),
             Contains("[bed] profile_file") && Contains("line 3") && Contains("not x,y"));
}

TEST_CASE("dummy layers follow a polyline with no gap and no overlap at its kinks", "[geometry][terrain]") {
  // A slope onto a level run-out (concave kink) and a level start over a drop (convex kink), each
  // at 30° and 45°. A square lattice leaves every point within Δx/√2 = 0.71 Δx of a site; the seam
  // between two lattices turned by 45° leaves points up to 0.8 Δx from one (measured): no hole a
  // particle of size Δx could pass, none as wide as the kernel support's 2.4 Δx.
  const double dx = 0.005;
  for (const char* profile : {"[[0, 0.3], [0.52, 0.0], [1.0, 0.0]]", "[[0, 0.0], [0.3, 0.0], [0.6, -0.3], [1.0, -0.3]]",
                              "[[0, 0.0], [0.3, 0.0], [0.82, -0.3]]"}) {
    INFO(profile);
    const Case c = load_case_from_string(with_bed(std::string("profile = ") + profile), "cases/t.toml");
    const LayerCheck k = check_layers(c);
    CHECK(k.max_gap <= 0.85 * dx);   // no gap
    CHECK(k.min_apart >= 0.4 * dx);  // no overlap
  }
}

TEST_CASE("a column on a later segment stands on it, with the K0 stress of that segment", "[geometry][terrain]") {
  // The column on the level second segment of a 20° first one: its base on the segment, its
  // vertical stress (in the world) ρ g depth.
  const Case c = load_case_from_string(with_bed("profile = [[0, 0.1], [0.275, 0.0], [1.0, 0.0]]", "position = 0.5"),
                                       "cases/t.toml");
  const Bed& bed = *c.bed;
  Domain d{};
  const Particles<2> p = build_particles<2>(c, bed, d);
  const Eigen::Matrix3d R = bed.to_world();
  double s_min = 1e9, n_min = 1e9;
  for (std::size_t a = 0; a < p.n_material; ++a) {
    const BedPoint b = bed.local(p.x[a].x(), p.x[a].y());
    CHECK(b.segment == 1);
    s_min = std::min(s_min, b.s), n_min = std::min(n_min, b.n);
    const Eigen::Matrix3d s = R * p.sigma[a] * R.transpose();  // world frame
    const double depth = c.height - b.n;
    CHECK(s(1, 1) == Approx(-c.density * c.gravity * depth).epsilon(1e-9));
    CHECK(s(0, 0) == Approx(-c.k0 * c.density * c.gravity * depth).epsilon(1e-9));
    CHECK(s(0, 1) == Approx(0.0).margin(1e-9 * c.density * c.gravity * c.height));
  }
  CHECK(s_min == Approx(0.5 + 0.5 * c.particle_spacing));
  CHECK(n_min == Approx(0.5 * c.particle_spacing));
}
