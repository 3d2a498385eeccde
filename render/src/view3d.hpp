// The 3D views: an oblique view of the whole run and a cut through an axis plane viewed
// square-on. Both are parallel projections: world point -> pixel is an affine map, so the
// picture's scale is the same everywhere and tests can say where a particle lands.
#pragma once

#include "gransph/render/render.hpp"

#include <array>
#include <optional>

namespace gransph::render {

using Vec3 = std::array<double, 3>;

inline double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// Screen axes in the world frame (x downslope, y up, z across the channel), orthonormal:
// `right` = screen x, `up` = screen y, `towards` = out of the screen, towards the camera.
struct Axes3D {
  Vec3 right, up, towards;
};

// The oblique view: the camera downslope (+x), in front (+z) and above (+y) the material,
// looking back at it, world y up on the screen.
Axes3D oblique_axes();
// The cut view of `clip`: looking at the plane AXIS = VALUE from its AXIS > VALUE side.
// z: x right, y up (as the 2D pictures); x: -z right, y up (looking upslope); y: x right,
// -z up (from above, the channel's front side at the bottom).
Axes3D cut_axes(char axis);

struct View3D {
  int width, height;
  Axes3D axes;
  Vec3 centre;           // world point at the window centre
  double world_per_pixel;
  double depth_half;     // half the drawn box's extent along `towards`, about `centre`
  std::array<double, 4> scene_px;  // the scene area in pixels: x0 x1 y0 y1

  std::array<double, 2> to_pixel(const Vec3& p) const {
    return {width / 2.0 + (dot(p, axes.right) - dot(centre, axes.right)) / world_per_pixel,
            height / 2.0 + (dot(p, axes.up) - dot(centre, axes.up)) / world_per_pixel};
  }
};

// Frames the box `bounds` (xmin xmax ymin ymax zmin zmax; particles of `radius` reach beyond it)
// seen along `axes` in a width x height picture, in the same scene area as the 2D pictures
// (between the title band and the colour-bar band).
View3D fit_view_3d(const std::array<double, 6>& bounds, const Axes3D& axes, double radius, int width,
                   int height);

// The box a --clip view frames: `bounds` with the cut axis' upper end lowered to the plane.
std::array<double, 6> clipped_bounds(std::array<double, 6> bounds, const Clip& clip);

inline int axis_index(char axis) { return axis == 'x' ? 0 : axis == 'y' ? 1 : 2; }

// Particle sizes in particle spacings: the oblique view's spheres (a little more than touching:
// the surface reads as a continuum and each particle's shading still shows) and the cut's flat
// discs (as in 2D: radius dx/sqrt(2) covers a square lattice).
inline constexpr double sphere_radius_spacings = 0.6;
inline constexpr double disc_radius_spacings = 0.72;

// The view of a 3D run whose particles span `bounds` (xmin xmax ymin ymax zmin zmax, the whole
// sequence): oblique without `clip`, else the cut's face.
View3D view_3d(const std::array<double, 6>& bounds, const std::optional<Clip>& clip, double spacing,
               int width, int height);

// The cut's layer drawn as the section: particles within this many particle spacings below the
// plane (the material further back is drawn faded, the boundary further back not at all).
inline constexpr double cut_layer_spacings = 2.0;

}  // namespace gransph::render
