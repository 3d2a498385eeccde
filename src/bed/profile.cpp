#include "bed/profile.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "reference/analytic.hpp"

namespace gransph {

namespace {
constexpr double deg = reference::degree;
// The normal to the left of t (0 − t_y, not −t_y: a tangent (1, 0) gives (+0, 1), the lattice's
// own normal, so that a straight bed's dummies carry the same bits as axis-aligned ones).
Profile::P left_normal(const Profile::P& t) { return {0.0 - t.y(), t.x()}; }

Eigen::Matrix3d rotation(double theta_deg) {
  // The computational x axis points down the first segment: (cos θ₀, −sin θ₀) in the world.
  const double th = theta_deg * deg;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  R(0, 0) = std::cos(th), R(0, 1) = std::sin(th);
  R(1, 0) = -std::sin(th), R(1, 1) = std::cos(th);
  return R;
}
}  // namespace

Profile Profile::straight(double inclination_deg, double length) {
  // Built in the computational frame directly, so that its tangent is (1, 0) to the bit.
  Profile b({P(0.0, 0.0), P(1.0, 0.0)});
  b.theta_deg_ = inclination_deg;
  b.to_world_ = rotation(inclination_deg);
  b.segments_ = {Segment{P(0.0, 0.0), P(1.0, 0.0), 0.0, length, inclination_deg}};
  b.origin_ = P::Zero();
  return b;
}

Profile::Profile(const std::vector<P>& world) {
  if (world.size() < 2) throw std::invalid_argument("a bed needs at least two points");
  for (std::size_t k = 1; k < world.size(); ++k)
    if (!(world[k].x() > world[k - 1].x())) throw std::invalid_argument("a bed's x must increase point to point");
  origin_ = world[0];
  const P d0 = world[1] - world[0];
  theta_deg_ = std::atan2(-d0.y(), d0.x()) / deg;
  to_world_ = rotation(theta_deg_);
  const Eigen::Matrix2d to_frame = to_world_.topLeftCorner<2, 2>().transpose();
  double s = 0.0;
  for (std::size_t k = 0; k + 1 < world.size(); ++k) {
    const P a = to_frame * (world[k] - world[0]), b = to_frame * (world[k + 1] - world[0]);
    const double len = (b - a).norm();
    const P d = world[k + 1] - world[k];
    segments_.push_back({a, (b - a) / len, s, len, std::atan2(-d.y(), d.x()) / deg});
    s += len;
  }
}

const Profile::Segment& Profile::segment_at(double s) const {
  // The last segment that starts at or before s (the first for s < 0).
  auto it = std::upper_bound(segments_.begin(), segments_.end(), s,
                             [](double v, const Segment& g) { return v < g.s; });
  return it == segments_.begin() ? segments_.front() : *std::prev(it);
}

BedPoint Profile::local(double x, double y) const {
  // The nearest point of the polyline, the first and last segments extended beyond the ends.
  const P q(x, y);
  BedPoint best{0.0, 0.0};
  double best_d2 = std::numeric_limits<double>::infinity();
  const std::size_t last = segments_.size() - 1;
  for (std::size_t k = 0; k <= last; ++k) {
    const Segment& g = segments_[k];
    const P d = q - g.start;
    const double tau = d.x() * g.t.x() + d.y() * g.t.y();
    const double lo = k == 0 ? -std::numeric_limits<double>::infinity() : 0.0;
    const double hi = k == last ? std::numeric_limits<double>::infinity() : g.length;
    const double c = std::clamp(tau, lo, hi);
    const P off = d - c * g.t;
    const double d2 = off.squaredNorm();
    if (!(d2 < best_d2)) continue;
    best_d2 = d2;
    const P nrm = left_normal(g.t);
    double n = d.x() * nrm.x() + d.y() * nrm.y();
    if (c != tau) {
      // Beyond a kink's vertex (outside both segments' feet): the distance to the vertex, signed
      // by the side of the two segments' mean normal.
      const Segment& other = segments_[c == lo ? k - 1 : k + 1];
      const P mean = nrm + left_normal(other.t);
      n = std::copysign(std::sqrt(d2), off.dot(mean));
    }
    best = {g.s + c, n, k};
  }
  return best;
}

Profile::P Profile::place(double s, double n) const { return place_on(segment_index(s), s, n); }

Profile::P Profile::place_on(std::size_t k, double s, double n) const {
  const Segment& g = segments_[k];
  return g.start + (s - g.s) * g.t + n * left_normal(g.t);
}

Profile::P Profile::normal(double s) const { return left_normal(segment_at(s).t); }
Profile::P Profile::tangent(double s) const { return segment_at(s).t; }

}  // namespace gransph
