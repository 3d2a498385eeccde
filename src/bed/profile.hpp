#pragma once
// A bed along a profile (2D, extruded across in 3D): a polyline in the world frame (x horizontal,
// y up), from its first point (the foot of the back wall; the world origin for a straight bed) to
// its last, the material above it. One of the Bed's implementations (bed/bed.hpp): the straight
// bed (Profile::straight) and the polyline through terrain points.
//
// The solver computes in the frame of the bed's first segment: x along it, y normal to it (z across
// in 3D), gravity g(sin θ₀, −cos θ₀). Today's straight inclined bed is a one-segment polyline, for
// which that frame is the bed frame and the queries are the coordinates themselves, to the bit
// (x = s, y = n); a terrain profile is a polyline of more points.
#include <vector>

#include <Eigen/Dense>

#include "core/types.hpp"
#include "reference/analytic.hpp"

namespace gransph {

// A place relative to the bed: arc length s from its first point, height n above it (normal).
struct BedPoint {
  double s, n;
  std::size_t segment = 0;  // the segment it is nearest to
};

class Profile {
 public:
  using P = Eigen::Vector2d;
  // A straight bed `length` long, falling at `inclination_deg` (down the slope towards +x).
  static Profile straight(double inclination_deg, double length);
  // The bed through `world` points (x strictly increasing; at least two), world frame.
  explicit Profile(const std::vector<P>& world);

  double length() const { return segments_.back().s + segments_.back().length; }
  // θ₀ of the first segment, in degrees: the computational frame is the world rotated by it.
  double frame_inclination() const { return theta_deg_; }
  // Computational frame → world: x_world = origin + R x (a rotation about the bed's first point,
  // z fixed; vectors and tensors rotate by R alone).
  const Eigen::Matrix3d& to_world() const { return to_world_; }
  const P& origin() const { return origin_; }
  // Gravity of magnitude g in the computational frame.
  template <int Dim>
  Vec<Dim> gravity(double g) const;

  // All below take and give the computational frame's in-plane (x, y); z across is not the bed's.
  // Where x lies relative to the bed: the nearest point of the polyline; n > 0 above it.
  BedPoint local(double x, double y) const;
  // The point at arc length s (extended straight beyond either end) and height n.
  P place(double s, double n) const;
  // The same on segment k's line, extended beyond its ends (for the lattice of its dummy layers).
  P place_on(std::size_t k, double s, double n) const;
  // The unit normal out of the bed (into the material) and the unit tangent (towards +s) at s.
  P normal(double s) const;
  P tangent(double s) const;
  std::size_t segments() const { return segments_.size(); }
  // The segment at arc length s (the first before the start, the last beyond the end).
  std::size_t segment_index(double s) const { return static_cast<std::size_t>(&segment_at(s) - segments_.data()); }
  // Arc length at the start of segment k, and its length.
  double segment_start(std::size_t k) const { return segments_[k].s; }
  double segment_length(std::size_t k) const { return segments_[k].length; }
  // Segment k's fall in the world [deg] (positive down towards +x), from its two world points.
  double segment_inclination(std::size_t k) const { return segments_[k].inclination_deg; }

 private:
  struct Segment {
    P start, t;       // first point and unit tangent, computational frame
    double s, length;  // arc length at the start, and the segment's length
    double inclination_deg;  // its fall in the world
  };
  const Segment& segment_at(double s) const;
  std::vector<Segment> segments_;
  double theta_deg_ = 0.0;
  Eigen::Matrix3d to_world_ = Eigen::Matrix3d::Identity();
  P origin_ = P::Zero();
};

template <int Dim>
Vec<Dim> Profile::gravity(double g) const {
  constexpr double deg = reference::degree;
  Vec<Dim> a = Vec<Dim>::Zero();
  a[0] = g * std::sin(theta_deg_ * deg), a[1] = -g * std::cos(theta_deg_ * deg);
  return a;
}

}  // namespace gransph
