#include "io/hazard_maps.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "reference/analytic.hpp"

namespace gransph {

namespace {
constexpr double nan = std::numeric_limits<double>::quiet_NaN();
}

HazardMaps::HazardMaps(const Surface& surface, double dx, const Particles<3>& initial, double release_volume)
    : surface_(surface), dx_(dx), release_volume_(release_volume) {
  const std::size_t cells = surface.dem().z.size();
  max_height_.assign(cells, 0.0), max_speed_.assign(cells, 0.0), arrival_.assign(cells, nan);
  crown_elevation_ = -std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < initial.n_material; ++a) {
    released_volume_ += initial.mass[a] / initial.rho[a];
    const Eigen::Vector3d w = surface.world_of(initial.x[a]);
    if (w.y() > crown_elevation_) crown_elevation_ = w.y(), crown_ = Eigen::Vector2d(w.x(), w.z());
  }
}

std::vector<double> HazardMaps::depth(const Particles<3>& p) const {
  const Raster& r = surface_.dem();
  std::vector<double> d(r.z.size(), 0.0);
  const double area = r.cell_x() * r.cell_y();
  for (std::size_t a = 0; a < p.n_material; ++a) {
    const Eigen::Vector2d m = surface_.map_of(p.x[a]);
    // Bilinear shares among the four cell centres around the map point (clamped at the grid's edge).
    const double fc = std::clamp((m.x() - r.geotransform[0]) / r.cell_x() - 0.5, 0.0, r.columns - 1.0);
    const double fr = std::clamp((r.geotransform[3] - m.y()) / r.cell_y() - 0.5, 0.0, r.rows - 1.0);
    const int c0 = std::min(static_cast<int>(fc), r.columns - 2), r0 = std::min(static_cast<int>(fr), r.rows - 2);
    const double u = fc - c0, v = fr - r0, vol = p.mass[a] / p.rho[a] / area;
    d[static_cast<std::size_t>(r0) * r.columns + c0] += (1 - u) * (1 - v) * vol;
    d[static_cast<std::size_t>(r0) * r.columns + c0 + 1] += u * (1 - v) * vol;
    d[static_cast<std::size_t>(r0 + 1) * r.columns + c0] += (1 - u) * v * vol;
    d[static_cast<std::size_t>(r0 + 1) * r.columns + c0 + 1] += u * v * vol;
  }
  return d;
}

HazardMaps::Travel HazardMaps::sample(const Particles<3>& p, double time, double bulk_begin, double bulk_end) {
  const Raster& r = surface_.dem();
  last_depth_ = depth(p);
  const double arrived = 0.05 * dx_;
  for (std::size_t k = 0; k < last_depth_.size(); ++k) {
    max_height_[k] = std::max(max_height_[k], last_depth_[k]);
    if (std::isnan(arrival_[k]) && last_depth_[k] >= arrived) arrival_[k] = time;
  }
  Travel t;
  double farthest = 0, drop = 0;
  for (std::size_t a = 0; a < p.n_material; ++a) {
    const Eigen::Vector2d m = surface_.map_of(p.x[a]);
    const auto [col, row] = r.cell_of(m.x(), m.y());
    if (col >= 0 && row >= 0 && col < r.columns && row < r.rows) {
      double& s = max_speed_[static_cast<std::size_t>(row) * r.columns + col];
      s = std::max(s, p.u[a].norm());
    }
    const double along = p.x[a].x();
    if (along < bulk_begin || along > bulk_end) continue;
    const Eigen::Vector3d w = surface_.world_of(p.x[a]);
    const double L = std::hypot(w.x() - crown_.x(), w.z() - crown_.y());
    if (L > farthest) farthest = L, drop = crown_elevation_ - w.y();
  }
  t.horizontal = farthest;
  if (farthest > 0) t.angle = std::atan2(drop, farthest) / reference::degree;
  travel_ = t;
  ++samples_;
  return t;
}

std::map<std::string, double> HazardMaps::summary() const {
  const Raster& r = surface_.dem();
  double deposited = 0;
  for (double d : last_depth_) deposited += d * r.cell_x() * r.cell_y();
  return {{"release_volume_m3", release_volume_},
          {"released_particle_volume_m3", released_volume_},
          {"deposit_volume_m3", deposited},
          {"deposit_to_release_volume", release_volume_ > 0 ? deposited / release_volume_ : nan},
          {"travel_horizontal_m", travel_.horizontal},
          {"travel_angle_deg", travel_.angle},
          {"crown_elevation_m", crown_elevation_},
          {"frames_sampled", samples_}};
}

std::map<std::string, double> HazardMaps::write(const std::filesystem::path& dir) const {
  const Raster& r = surface_.dem();
  auto masked = [&](std::vector<double> v) {
    for (std::size_t k = 0; k < v.size(); ++k)
      if (std::isnan(r.z[k])) v[k] = nan;  // no data in the DEM: none in the maps
    return v;
  };
  std::filesystem::create_directories(dir);
  write_geotiff(dir / "max_flow_height.tif", r, masked(max_height_), "maximum flow height [m] (vertical)");
  write_geotiff(dir / "max_speed.tif", r, masked(max_speed_), "maximum speed [m/s]");
  write_geotiff(dir / "deposit_depth.tif", r, masked(last_depth_), "deposit depth [m] (vertical)");
  write_geotiff(dir / "arrival_time.tif", r, masked(arrival_), "time of arrival [s] (flow 5 % of dx deep)");
  return summary();
}

}  // namespace gransph
