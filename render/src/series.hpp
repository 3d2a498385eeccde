// A run's frames as the renderer's first pass finds them: the selected frames' extent, each
// field's extremes and times, and the frames themselves while they are small enough to keep.
#pragma once

#include "analysis/pvd.hpp"
#include "draw_data.hpp"
#include "gransph/render/render.hpp"

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace gransph::render {

struct FrameSeries {
  analysis::Pvd pvd;
  std::vector<size_t> selected;  // pvd positions drawn
  std::vector<DrawData> cache;   // per selected frame, if caching
  bool caching = true;
  std::vector<double> times;     // per selected frame
  std::array<double, 4> bounds{1, -1, 1, -1};
  std::array<double, 2> z_bounds{1, -1};
  std::array<double, 2> material_along_clip{INFINITY, -INFINITY};  // --clip: the material's extent
  bool three_d = false;
  std::vector<double> max, min;  // per field
  std::optional<double> spacing;
  std::optional<double> inclination;  // the bed frame's, from the first frame

  // Selected frame n: moved out of the cache (once), or read again.
  DrawData take(size_t n, const std::vector<std::string>& fields);
  // Selected frame n, copied from the cache or read again.
  DrawData copy(size_t n, const std::vector<std::string>& fields) const;
  // The selected frame nearest in time to `t` (ties: the earlier).
  size_t nearest(double t) const;
};

// The first pass over `selected` frames of `pvd`, keeping the frames while they stay within
// `budget` bytes.
FrameSeries scan(analysis::Pvd pvd, std::vector<size_t> selected, const Options& opts, double budget);

// Grows the box xmin xmax ymin ymax `bounds` by `more` (either may be empty: min > max).
void grow(std::array<double, 4>& bounds, const std::array<double, 4>& more);

// Decimals for "t = ... s" that tell consecutive frames apart.
int time_decimals(const std::vector<double>& times);

}  // namespace gransph::render
