#pragma once
// The bed: the seam everything asks where a point is relative to the ground — the builders, the
// domain check, the wall contact (through the dummies' normals the builders take from it), the
// diagnostics and the output. In Dim dimensions, in the computational frame: how high above the
// bed a point is (along the normal), the normal there, the nearest point on it, and how far along
// it (for the front and the domain's ends).
//
// Three implementations: the straight bed and the polyline through terrain points (Profile,
// bed/profile.hpp: in-plane, extruded across in 3D), and a surface from a DEM (Surface,
// bed/surface.hpp: 3D). Built once, by the case loader (Case::bed), and shared by the solver and
// the output; per particle the queries dispatch on which one it holds (never per neighbour pair).
//
// The solver computes in the bed's frame: for a profile that of its first segment (x along it, y
// normal to it, z across), for a surface that of its mean plane (x down its fall line); gravity
// g(sin θ₀, −cos θ₀) in both. A straight bed is the bed frame to the bit: its queries are the
// coordinates themselves (x = s, y = n).
#include <memory>
#include <stdexcept>
#include <variant>
#include <vector>

#include <Eigen/Dense>

#include "bed/profile.hpp"
#include "bed/surface.hpp"
#include "core/types.hpp"
#include "reference/analytic.hpp"

namespace gransph {

class Bed {
 public:
  using P = Profile::P;
  // A straight bed `length` long, falling at `inclination_deg` (down the slope towards +x).
  static Bed straight(double inclination_deg, double length) { return Bed(Profile::straight(inclination_deg, length)); }
  // The bed through `world` points (x strictly increasing; at least two), world frame.
  explicit Bed(const std::vector<P>& world) : impl_(Profile(world)) {}
  explicit Bed(Profile p) : impl_(std::move(p)) {}
  // A DEM's surface (3D).
  explicit Bed(std::shared_ptr<const Surface> s) : impl_(std::move(s)) {}

  // ---- The seam (Dim dimensions, computational frame) ----
  // Where x lies: how far along the bed (a profile's arc length of the nearest point; a surface's
  // x, down its mean fall line) and how high above it, along the normal (n > 0 above; NaN off a
  // surface's data).
  template <int Dim>
  BedPoint local(const Vec<Dim>& x) const;
  template <int Dim>
  double height(const Vec<Dim>& x) const { return local<Dim>(x).n; }
  // The unit normal out of the bed at the point nearest to x, and that point.
  template <int Dim>
  Vec<Dim> normal(const Vec<Dim>& x) const;
  template <int Dim>
  Vec<Dim> nearest(const Vec<Dim>& x) const;

  // The frame: θ₀ [deg], computational frame → world (x_world = world_origin() + R x; vectors and
  // tensors rotate by R alone), gravity of magnitude g.
  double frame_inclination() const { return surface() ? surface()->inclination() : prof().frame_inclination(); }
  const Eigen::Matrix3d& to_world() const { return surface() ? surface()->to_world() : prof().to_world(); }
  Eigen::Vector3d world_origin() const {
    if (surface()) return surface()->origin();
    return Eigen::Vector3d(prof().origin().x(), prof().origin().y(), 0.0);
  }
  template <int Dim>
  Vec<Dim> gravity(double g) const;
  // Its extent along: a profile's arc length; a surface's grid along x.
  double length() const {
    if (const Surface* s = surface()) return s->length();
    return prof().length();
  }

  // ---- Which implementation: for what only it can do (a lattice laid along a profile, a map) ----
  const Profile* profile() const { return std::get_if<Profile>(&impl_); }
  const Surface* surface() const {
    const auto* s = std::get_if<std::shared_ptr<const Surface>>(&impl_);
    return s ? s->get() : nullptr;
  }

  // ---- A profile's own in-plane queries (bed/profile.hpp); a surface has none ----
  BedPoint local(double x, double y) const { return prof().local(x, y); }
  P place(double s, double n) const { return prof().place(s, n); }
  P place_on(std::size_t k, double s, double n) const { return prof().place_on(k, s, n); }
  P normal(double s) const { return prof().normal(s); }
  P tangent(double s) const { return prof().tangent(s); }
  std::size_t segments() const { return prof().segments(); }
  std::size_t segment_index(double s) const { return prof().segment_index(s); }
  double segment_start(std::size_t k) const { return prof().segment_start(k); }
  double segment_length(std::size_t k) const { return prof().segment_length(k); }
  double segment_inclination(std::size_t k) const { return prof().segment_inclination(k); }
  const P& origin() const { return prof().origin(); }

 private:
  const Profile& prof() const {
    if (const Profile* p = profile()) return *p;
    throw std::logic_error("a profile's query asked of a surface bed");
  }
  std::variant<Profile, std::shared_ptr<const Surface>> impl_;
};

template <int Dim>
BedPoint Bed::local(const Vec<Dim>& x) const {
  if (const Profile* p = profile()) return p->local(x[0], x[1]);
  if constexpr (Dim == 3) return {x[0], surface()->foot(x).height, 0};
  return {x[0], std::numeric_limits<double>::quiet_NaN(), 0};
}

template <int Dim>
Vec<Dim> Bed::normal(const Vec<Dim>& x) const {
  Vec<Dim> v = Vec<Dim>::Zero();
  if (const Profile* p = profile()) {
    const P n = p->normal(p->local(x[0], x[1]).s);
    v[0] = n.x(), v[1] = n.y();
  } else if constexpr (Dim == 3) {
    v = surface()->foot(x).normal;
  }
  return v;
}

template <int Dim>
Vec<Dim> Bed::nearest(const Vec<Dim>& x) const {
  Vec<Dim> v = x;
  if (const Profile* p = profile()) {
    const P q = p->place(p->local(x[0], x[1]).s, 0.0);
    v[0] = q.x(), v[1] = q.y();
  } else if constexpr (Dim == 3) {
    v = surface()->foot(x).point;
  }
  return v;
}

template <int Dim>
Vec<Dim> Bed::gravity(double g) const {
  if (const Profile* p = profile()) return p->gravity<Dim>(g);
  // The mean plane's frame: its y axis is tilted by θ₀ about z, as a straight bed's.
  constexpr double deg = reference::degree;
  Vec<Dim> a = Vec<Dim>::Zero();
  a[0] = g * std::sin(frame_inclination() * deg), a[1] = -g * std::cos(frame_inclination() * deg);
  return a;
}

}  // namespace gransph
