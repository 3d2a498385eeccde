// Line and scatter charts drawn off-screen (OSMesa) with VTK's charts (vtkChartXY in a
// vtkContextScene) and written as small PNGs, for `gransph report`.
#pragma once

#include <array>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace gransph::render {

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

// One OSMesa context reused for every chart of a report.
class ChartWriter {
 public:
  ChartWriter(int width = 900, int height = 600);  // throws std::runtime_error
  ~ChartWriter();
  ChartWriter(const ChartWriter&) = delete;
  ChartWriter& operator=(const ChartWriter&) = delete;

  // Draws `chart` and writes it to `png` (whole or not at all). Throws std::runtime_error when
  // the chart has no data or renders blank.
  void write(const Chart& chart, const std::filesystem::path& png);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gransph::render
