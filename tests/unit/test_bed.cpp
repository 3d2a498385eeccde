// The Bed: a straight bed's queries are its frame's coordinates to the bit; a polyline's are the
// arc length and height of the nearest point, across kinks of either sense.
#include <catch2/catch.hpp>

#include <cmath>
#include <stdexcept>

#include "bed/bed.hpp"

using namespace gransph;
using P = Bed::P;

TEST_CASE("a straight bed: its frame is the bed frame, to the bit", "[bed]") {
  const Bed bed = Bed::straight(10.0, 2.0);
  CHECK(bed.length() == 2.0);
  CHECK(bed.segments() == 1);
  for (const P& q : {P(0.123, 0.0456), P(-0.01, 0.3), P(2.5, -0.004), P(1e-3, 7.0)}) {
    const BedPoint b = bed.local(q.x(), q.y());
    CHECK(b.s == q.x());  // exact: the builders, domain check and diagnostics rely on it
    CHECK(b.n == q.y());
    const P back = bed.place(q.x(), q.y());
    CHECK(back.x() == q.x());
    CHECK(back.y() == q.y());
  }
  // The lattice's own normal and tangent, signed zeros included.
  CHECK(std::signbit(bed.normal(0.3).x()) == false);
  CHECK(bed.normal(0.3).y() == 1.0);
  CHECK(bed.tangent(0.3) == P(1.0, 0.0));
  // Gravity in the bed frame, and the rotation into the world: the x axis points down the slope.
  const Vec<2> g = bed.gravity<2>(9.81);
  CHECK(g.x() == Approx(9.81 * std::sin(10.0 * M_PI / 180.0)));
  CHECK(g.y() == Approx(-9.81 * std::cos(10.0 * M_PI / 180.0)));
  const Eigen::Vector3d down = bed.to_world() * Eigen::Vector3d(1.0, 0.0, 0.0);
  CHECK(down.x() == Approx(std::cos(10.0 * M_PI / 180.0)));
  CHECK(down.y() == Approx(-std::sin(10.0 * M_PI / 180.0)));
  const Eigen::Vector3d g_world = bed.to_world() * Eigen::Vector3d(g.x(), g.y(), 0.0);
  CHECK(g_world.x() == Approx(0.0).margin(1e-12));
  CHECK(g_world.y() == Approx(-9.81));
}

TEST_CASE("a polyline bed: a slope onto a horizontal run-out", "[bed]") {
  // 30° down over 1 m (world), then flat for 2 m.
  const double th = 30.0 * M_PI / 180.0;
  const P kink(std::cos(th), -std::sin(th));
  const Bed bed({P(0.0, 0.0), kink, kink + P(2.0, 0.0)});
  CHECK(bed.segments() == 2);
  CHECK(bed.length() == Approx(3.0));
  CHECK(bed.frame_inclination() == Approx(30.0));
  // Work in the world: the computational frame is the world rotated by θ₀.
  const Eigen::Matrix2d to_frame = bed.to_world().topLeftCorner<2, 2>().transpose();
  auto local_of_world = [&](P w) {
    const P q = to_frame * w;
    return bed.local(q.x(), q.y());
  };
  // On the slope, 0.1 m above it.
  const P on_slope = 0.5 * kink + 0.1 * P(std::sin(th), std::cos(th));
  CHECK(local_of_world(on_slope).s == Approx(0.5));
  CHECK(local_of_world(on_slope).n == Approx(0.1));
  // On the run-out, 0.2 m above it, 1 m past the kink.
  const BedPoint r = local_of_world(kink + P(1.0, 0.2));
  CHECK(r.s == Approx(2.0));
  CHECK(r.n == Approx(0.2));
  // Below the run-out (inside the dummy layers): negative height.
  CHECK(local_of_world(kink + P(1.0, -0.01)).n == Approx(-0.01));
  // Past the end: s beyond the length, the last segment extended.
  CHECK(local_of_world(kink + P(2.5, 0.05)).s == Approx(3.5));
  // Behind the start: s < 0, the first segment extended.
  CHECK(local_of_world(P(-0.1 * std::cos(th), 0.1 * std::sin(th))).s == Approx(-0.1));
  // The kink is concave seen from above (the bed bends up): a point 5 cm above it is nearest to
  // the slope, 5 cos 30° cm from it, at 5 sin 30° cm before the kink.
  const BedPoint k = local_of_world(kink + P(0.0, 0.05));
  CHECK(k.n == Approx(0.05 * std::cos(th)));
  CHECK(k.s == Approx(1.0 - 0.05 * std::sin(th)));
  // Placing and locating are inverse on either segment.
  for (const double s : {0.3, 0.9, 1.4, 2.7}) {
    const P q = bed.place(s, 0.04);
    const BedPoint b = bed.local(q.x(), q.y());
    CHECK(b.s == Approx(s));
    CHECK(b.n == Approx(0.04));
  }
  // The normal on the run-out points straight up in the world.
  const Eigen::Vector3d up = bed.to_world() * Eigen::Vector3d(bed.normal(2.0).x(), bed.normal(2.0).y(), 0.0);
  CHECK(up.x() == Approx(0.0).margin(1e-12));
  CHECK(up.y() == Approx(1.0));
}

TEST_CASE("a convex kink: the wedge above the vertex is at its distance from it", "[bed]") {
  // Flat for 1 m, then down at 45°: above the vertex the feet of both segments miss.
  const Bed bed({P(0.0, 0.0), P(1.0, 0.0), P(2.0, -1.0)});
  const P above(1.0 + 0.01, 0.1);  // just past the vertex, above it
  const BedPoint b = bed.local(above.x(), above.y());
  CHECK(b.s == Approx(1.0));
  CHECK(b.n == Approx(std::hypot(0.01, 0.1)));
  // Below the vertex (inside the bed) the height is negative.
  CHECK(bed.local(1.0, -0.05).n < 0.0);
}

TEST_CASE("a bed needs two points with x increasing", "[bed]") {
  CHECK_THROWS_AS(Bed({P(0.0, 0.0)}), std::invalid_argument);
  CHECK_THROWS_AS(Bed({P(0.0, 0.0), P(1.0, 0.0), P(1.0, 1.0)}), std::invalid_argument);
}
