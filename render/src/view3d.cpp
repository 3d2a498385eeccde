#include "view3d.hpp"

#include "scene.hpp"

#include <algorithm>
#include <cmath>

namespace gransph::render {
namespace {

Vec3 normalised(const Vec3& v) {
  const double n = std::sqrt(dot(v, v));
  return {v[0] / n, v[1] / n, v[2] / n};
}

Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

}  // namespace

Axes3D oblique_axes() {
  // Azimuth ~30 degrees off the front towards downslope, elevation ~27 degrees.
  const Vec3 towards = normalised({0.55, 0.55, 1.0});
  // World up, made orthogonal to the viewing direction.
  const Vec3 world_up{0, 1, 0};
  const double k = dot(world_up, towards);
  const Vec3 up = normalised({world_up[0] - k * towards[0], world_up[1] - k * towards[1],
                              world_up[2] - k * towards[2]});
  return {cross(up, towards), up, towards};
}

Axes3D cut_axes(char axis) {
  if (axis == 'x') return {{0, 0, -1}, {0, 1, 0}, {1, 0, 0}};
  if (axis == 'y') return {{1, 0, 0}, {0, 0, -1}, {0, 1, 0}};
  return {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
}

View3D fit_view_3d(const std::array<double, 6>& bounds, const Axes3D& axes, double radius, int width,
                   int height) {
  std::array<double, 6> b = bounds;
  if (!(b[0] <= b[1] && b[2] <= b[3] && b[4] <= b[5])) b = {0, 1, 0, 1, 0, 1};  // nothing to frame
  // The box's extent along each screen axis (its corners' projections).
  double r0 = INFINITY, r1 = -INFINITY, u0 = INFINITY, u1 = -INFINITY, t0 = INFINITY, t1 = -INFINITY;
  for (int c = 0; c < 8; ++c) {
    const Vec3 p{b[c & 1], b[2 + ((c >> 1) & 1)], b[4 + ((c >> 2) & 1)]};
    const double r = dot(p, axes.right), u = dot(p, axes.up), t = dot(p, axes.towards);
    r0 = std::min(r0, r), r1 = std::max(r1, r);
    u0 = std::min(u0, u), u1 = std::max(u1, u);
    t0 = std::min(t0, t), t1 = std::max(t1, t);
  }
  // Margin and scene area as the 2D pictures (fit_view).
  const double extent = std::max({r1 - r0, u1 - u0, 4 * radius, 1e-9});
  const double margin = radius + 0.04 * extent;
  r0 -= margin, r1 += margin, u0 -= margin, u1 += margin;
  const std::array<double, 4> area = scene_area(width, height);
  const double s = std::max((r1 - r0) / (area[1] - area[0]), (u1 - u0) / (area[3] - area[2]));
  const double ax = (area[0] + area[1]) / 2, ay = (area[2] + area[3]) / 2;
  const double rc = (r0 + r1) / 2 - (ax - width / 2.0) * s;
  const double uc = (u0 + u1) / 2 - (ay - height / 2.0) * s;
  const double tc = (t0 + t1) / 2;
  View3D v{width, height, axes, {}, s, (t1 - t0) / 2 + radius, area};
  for (int k = 0; k < 3; ++k)
    v.centre[k] = rc * axes.right[k] + uc * axes.up[k] + tc * axes.towards[k];
  return v;
}

std::array<double, 6> clipped_bounds(std::array<double, 6> bounds, const Clip& clip) {
  const int a = axis_index(clip.axis);
  bounds[2 * a + 1] = std::min(bounds[2 * a + 1], clip.value);
  bounds[2 * a] = std::min(bounds[2 * a], bounds[2 * a + 1]);
  return bounds;
}

View3D view_3d(const std::array<double, 6>& bounds, const std::optional<Clip>& clip, double spacing,
               int width, int height) {
  if (clip)
    return fit_view_3d(clipped_bounds(bounds, *clip), cut_axes(clip->axis), disc_radius_spacings * spacing,
                       width, height);
  return fit_view_3d(bounds, oblique_axes(), sphere_radius_spacings * spacing, width, height);
}

}  // namespace gransph::render
