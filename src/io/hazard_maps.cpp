#include "io/hazard_maps.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <tuple>
#include <utility>

#include "core/error.hpp"
#include "reference/analytic.hpp"

namespace gransph {

namespace {
constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr double depth_units = 1099511627776.0;  // 2⁴⁰: a depth in integers of 2⁻⁴⁰ Δx (exact sums)
constexpr double volume_units = 1073741824.0;    // 2³⁰: a volume in integers of 2⁻³⁰ Δx³

// The largest of v over the ranks.
double max_over_ranks(double v, const ProfileReduce& reduce) {
  reduce.max(&v, 1);
  return v;
}

// The largest (a, b) over the ranks, a first: b is the largest among those with the largest a.
std::pair<double, double> max_pair_over_ranks(double a, double b, const ProfileReduce& reduce) {
  const double a_max = max_over_ranks(a, reduce);
  return {a_max, max_over_ranks(a == a_max ? b : -std::numeric_limits<double>::infinity(), reduce)};
}
}  // namespace

HazardMaps::HazardMaps(const Surface& surface, double dx, const Particles<3>& initial, double release_volume,
                       const ProfileReduce& reduce)
    : surface_(surface), dx_(dx), release_volume_(release_volume) {
  const std::size_t cells = surface.dem().z.size();
  max_height_.assign(cells, 0.0), max_speed_.assign(cells, 0.0), arrival_.assign(cells, nan);
  // The crown: the highest particle (the largest x, then z, among equals), over the ranks.
  constexpr double inf = std::numeric_limits<double>::infinity();
  double top = -inf, x = -inf, z = -inf;
  long volume = 0;
  const double unit = dx * dx * dx / volume_units;
  for (std::size_t a = 0; a < initial.n_material; ++a) {
    volume += std::llround(initial.mass[a] / initial.rho[a] / unit);
    const Eigen::Vector3d w = surface.world_of(initial.x[a]);
    if (w.y() > top || (w.y() == top && (w.x() > x || (w.x() == x && w.z() > z)))) top = w.y(), x = w.x(), z = w.z();
  }
  reduce.sum(&volume, 1);
  released_volume_ = static_cast<double>(volume) * unit;
  const auto [top_all, x_all] = max_pair_over_ranks(top, x, reduce);
  const double z_all = max_over_ranks(top == top_all && x == x_all ? z : -inf, reduce);
  crown_elevation_ = top_all, crown_ = Eigen::Vector2d(x_all, z_all);
}

std::vector<double> HazardMaps::depth(const Particles<3>& p, const ProfileReduce& reduce) const {
  const Raster& r = surface_.dem();
  std::vector<long> d(r.z.size(), 0);
  const double area = r.cell_x() * r.cell_y(), unit = dx_ / depth_units;
  auto add = [&](int row, int col, double share) { d[static_cast<std::size_t>(row) * r.columns + col] += std::llround(share / unit); };
  for (std::size_t a = 0; a < p.n_material; ++a) {
    const Eigen::Vector2d m = surface_.map_of(p.x[a]);
    // Bilinear shares among the four cell centres around the map point (clamped at the grid's edge).
    const double fc = std::clamp((m.x() - r.geotransform[0]) / r.cell_x() - 0.5, 0.0, r.columns - 1.0);
    const double fr = std::clamp((r.geotransform[3] - m.y()) / r.cell_y() - 0.5, 0.0, r.rows - 1.0);
    const int c0 = std::min(static_cast<int>(fc), r.columns - 2), r0 = std::min(static_cast<int>(fr), r.rows - 2);
    const double u = fc - c0, v = fr - r0, vol = p.mass[a] / p.rho[a] / area;
    add(r0, c0, (1 - u) * (1 - v) * vol), add(r0, c0 + 1, u * (1 - v) * vol);
    add(r0 + 1, c0, (1 - u) * v * vol), add(r0 + 1, c0 + 1, u * v * vol);
  }
  reduce.sum(d.data(), static_cast<int>(d.size()));
  std::vector<double> out(d.size());
  for (std::size_t k = 0; k < d.size(); ++k) out[k] = static_cast<double>(d[k]) * unit;
  return out;
}

HazardMaps::Travel HazardMaps::sample(const Particles<3>& p, double time, double bulk_begin, double bulk_end,
                                      const ProfileReduce& reduce) {
  const Raster& r = surface_.dem();
  last_depth_ = depth(p, reduce);
  const double arrived = 0.05 * dx_;
  for (std::size_t k = 0; k < last_depth_.size(); ++k) {
    max_height_[k] = std::max(max_height_[k], last_depth_[k]);
    if (std::isnan(arrival_[k]) && last_depth_[k] >= arrived) arrival_[k] = time;
  }
  std::vector<double> speed(max_speed_.size(), 0.0);
  double farthest = 0, drop = -std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < p.n_material; ++a) {
    const Eigen::Vector2d m = surface_.map_of(p.x[a]);
    const auto [col, row] = r.cell_of(m.x(), m.y());
    if (col >= 0 && row >= 0 && col < r.columns && row < r.rows) {
      double& s = speed[static_cast<std::size_t>(row) * r.columns + col];
      s = std::max(s, p.u[a].norm());
    }
    const double along = p.x[a].x();
    if (along < bulk_begin || along > bulk_end) continue;
    const Eigen::Vector3d w = surface_.world_of(p.x[a]);
    const double L = std::hypot(w.x() - crown_.x(), w.z() - crown_.y()), D = crown_elevation_ - w.y();
    if (L > farthest || (L == farthest && D > drop)) farthest = L, drop = D;
  }
  reduce.max(speed.data(), static_cast<int>(speed.size()));
  for (std::size_t k = 0; k < speed.size(); ++k) max_speed_[k] = std::max(max_speed_[k], speed[k]);
  std::tie(farthest, drop) = max_pair_over_ranks(farthest, drop, reduce);
  Travel t;
  t.horizontal = farthest;
  if (farthest > 0) t.angle = std::atan2(drop, farthest) / reference::degree;
  travel_ = t;
  ++samples_;
  return t;
}

template <class Self, class F>
void HazardMaps::each_part(Self& m, F&& f) {
  f(&m.released_volume_, 1), f(&m.crown_elevation_, 1), f(m.crown_.data(), 2), f(&m.travel_.horizontal, 1);
  f(&m.travel_.angle, 1), f(&m.samples_, 1);
  for (auto* grid : {&m.max_height_, &m.max_speed_, &m.arrival_, &m.last_depth_}) f(grid->data(), grid->size());
}

std::string HazardMaps::state() const {
  std::string out;
  each_part(*this, [&](const double* v, std::size_t n) { out.append(reinterpret_cast<const char*>(v), n * sizeof(double)); });
  return out;
}

void HazardMaps::restore(const std::string& bytes) {
  last_depth_.assign(max_height_.size(), 0.0);
  std::size_t size = 0;
  each_part(*this, [&](double*, std::size_t n) { size += n * sizeof(double); });
  if (bytes.size() != size) throw Error("the checkpoint's hazard maps are not of this DEM window's grid");
  std::size_t at = 0;
  each_part(*this, [&](double* v, std::size_t n) {
    std::memcpy(v, bytes.data() + at, n * sizeof(double));
    at += n * sizeof(double);
  });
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
