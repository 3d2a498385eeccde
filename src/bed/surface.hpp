#pragma once
// A bed given as a surface, from a DEM (bed/raster.hpp): one of the Bed's implementations
// (bed/bed.hpp), for 3D runs on terrain.
//
// Frames. The raster's map coordinates (E, N) in its CRS become a local world frame with the
// house's axes: x = E − E₀ east, y the elevation up, z = N₀ − N south (right-handed), where (E₀, N₀)
// is the window's north-west corner; the output states E₀, N₀ and the CRS, so that ParaView, QGIS
// and the hazard maps line up. The solver computes in the frame of the DEM's mean plane (least
// squares over the window): x down its fall line, y normal to it, z across; gravity
// g(sin θ₀, −cos θ₀, 0) as for a straight bed at θ₀. On a plane the surface is y = 0 of that
// frame, as a straight bed's is.
//
// The surface is the DEM resampled every `spacing` on a grid of that frame, y = F(x, z), bilinear
// between the nodes; its normal is interpolated from the nodes' central-difference gradients (so
// that it turns smoothly, not cell by cell).
#include <memory>
#include <vector>

#include <Eigen/Dense>

#include "bed/raster.hpp"

namespace gransph {

class Surface {
 public:
  using V3 = Eigen::Vector3d;
  Surface(std::shared_ptr<const Raster> dem, double spacing);

  const Raster& dem() const { return *dem_; }
  // The local world: map (E, N) = (E₀ + x, N₀ − z).
  double map_origin_x() const { return e0_; }
  double map_origin_y() const { return n0_; }
  // Computational frame → local world: x_world = origin + R x.
  const Eigen::Matrix3d& to_world() const { return to_world_; }
  const V3& origin() const { return origin_; }
  double inclination() const { return theta_deg_; }  // θ₀ of the mean plane [deg]

  // The surface's height F(x, z) in the computational frame (NaN off the grid or over no data),
  // and its unit normal there (out of the bed).
  double surface_y(double x, double z) const;
  V3 normal_at(double x, double z) const;
  // The nearest point of the surface to q, its height above it (signed, along the normal there)
  // and the normal; NaN off the surface.
  struct Foot {
    V3 point, normal;
    double height;
  };
  Foot foot(const V3& q) const;

  // Between the computational frame, the local world and the map.
  V3 world_of(const V3& x) const { return origin_ + to_world_ * x; }
  Eigen::Vector2d map_of(const V3& x) const;
  V3 frame_of_world(const V3& w) const { return to_world_.transpose() * (w - origin_); }
  // The DEM's elevation under a computational point (vertically, at its map position).
  double dem_elevation_under(const V3& x) const;

  // The resampled grid: nodes (x₀ + i h, z₀ + k h), i < nx, k < nz.
  double spacing() const { return h_; }
  int nx() const { return nx_; }
  int nz() const { return nz_; }
  // The grid's extent down the fall line (x) and across (z) [m].
  double length() const { return (nx_ - 1) * h_; }
  double width() const { return (nz_ - 1) * h_; }
  double x0() const { return x0_; }
  double z0() const { return z0_; }
  double node_y(int i, int k) const { return y_[index(i, k)]; }
  // Its slope against the frame [rad] and the largest principal curvature there [1/m] (convex > 0).
  double node_slope(int i, int k) const;
  double node_convexity(int i, int k) const;

 private:
  std::size_t index(int i, int k) const { return static_cast<std::size_t>(k) * nx_ + i; }
  double bilinear(const std::vector<double>& f, double x, double z) const;
  std::shared_ptr<const Raster> dem_;
  double e0_ = 0, n0_ = 0, theta_deg_ = 0;
  Eigen::Matrix3d to_world_ = Eigen::Matrix3d::Identity();
  V3 origin_ = V3::Zero();
  double h_ = 1, x0_ = 0, z0_ = 0;
  int nx_ = 0, nz_ = 0;
  std::vector<double> y_, gx_, gz_;  // F and its gradient at the nodes
};

}  // namespace gransph
