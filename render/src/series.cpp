#include "series.hpp"

#include "view3d.hpp"

#include <algorithm>
#include <cmath>

namespace gransph::render {

DrawData FrameSeries::take(size_t n, const std::vector<std::string>& fields) {
  return caching ? std::move(cache[n]) : read_draw_data(pvd.frames[selected[n]].file, fields);
}

DrawData FrameSeries::copy(size_t n, const std::vector<std::string>& fields) const {
  return caching ? cache[n] : read_draw_data(pvd.frames[selected[n]].file, fields);
}

size_t FrameSeries::nearest(double t) const {
  size_t best = 0;
  for (size_t n = 1; n < times.size(); ++n)
    if (std::abs(times[n] - t) < std::abs(times[best] - t)) best = n;
  return best;
}

void grow(std::array<double, 4>& bounds, const std::array<double, 4>& more) {
  if (!(more[0] <= more[1])) return;
  const bool first = !(bounds[0] <= bounds[1]);
  for (int k = 0; k < 4; k += 2) {
    bounds[k] = first ? more[k] : std::min(bounds[k], more[k]);
    bounds[k + 1] = first ? more[k + 1] : std::max(bounds[k + 1], more[k + 1]);
  }
}

FrameSeries scan(analysis::Pvd pvd, std::vector<size_t> selected, const Options& opts, double budget) {
  FrameSeries s;
  s.pvd = std::move(pvd);
  s.selected = std::move(selected);
  s.max.assign(opts.fields.size(), 0.0);
  s.min.assign(opts.fields.size(), INFINITY);
  double cached = 0;
  for (size_t i : s.selected) {
    DrawData f = read_draw_data(s.pvd.frames[i].file, opts.fields);
    s.times.push_back(f.time.value_or(s.pvd.frames[i].timestep));
    if (f.bounds[0] <= f.bounds[1]) {
      const bool first = !(s.bounds[0] <= s.bounds[1]);
      grow(s.bounds, f.bounds);
      s.z_bounds[0] = first ? f.z_bounds[0] : std::min(s.z_bounds[0], f.z_bounds[0]);
      s.z_bounds[1] = first ? f.z_bounds[1] : std::max(s.z_bounds[1], f.z_bounds[1]);
    }
    s.three_d = s.three_d || f.is_3d();
    if (opts.clip && f.material->GetNumberOfPoints() > 0) {
      double b[6];
      f.material->GetBounds(b);
      const int a = axis_index(opts.clip->axis);
      s.material_along_clip = {std::min(s.material_along_clip[0], b[2 * a]),
                               std::max(s.material_along_clip[1], b[2 * a + 1])};
    }
    for (size_t k = 0; k < opts.fields.size(); ++k)
      if (f.material->GetNumberOfPoints() > 0) {
        s.max[k] = std::max(s.max[k], f.field_max[opts.fields[k]]);
        s.min[k] = std::min(s.min[k], f.field_min[opts.fields[k]]);
      }
    if (!s.spacing) s.spacing = infer_spacing(f);
    if (!s.inclination) s.inclination = f.inclination;
    cached += (f.material->GetNumberOfPoints() * (12.0 + 4.0 * opts.fields.size()) +
               f.boundary->GetNumberOfPoints() * 12.0);
    s.caching = s.caching && cached <= budget;
    if (s.caching) s.cache.push_back(std::move(f));
  }
  if (!s.caching) s.cache.clear();
  return s;
}

int time_decimals(const std::vector<double>& times) {
  double step = INFINITY;
  for (size_t i = 1; i < times.size(); ++i)
    if (double d = std::abs(times[i] - times[i - 1]); d > 0) step = std::min(step, d);
  if (!std::isfinite(step)) return 3;
  return std::clamp(static_cast<int>(std::ceil(-std::log10(step) - 1e-9)), 2, 6);
}

}  // namespace gransph::render
