// A chart of the report as plain data: what the renderer draws (render/src/charts.cpp) and the
// studies fill. No drawing here.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace gransph::analysis {

struct Series {
  enum class Style { line, dashed, points };
  std::string label;  // legend entry (unique within a chart)
  std::vector<double> x, y;
  Style style = Style::line;
  int colour = -1;  // index into the palette; -1: the next one
};

struct Chart {
  std::string title, x_label, y_label;
  std::vector<Series> series;
  std::optional<std::pair<double, double>> x_range, y_range;
  bool legend = true;
  bool legend_left = false;  // top left instead of top right (curves rising to the right)
};

}  // namespace gransph::analysis
