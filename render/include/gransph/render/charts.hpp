// Line and scatter charts drawn off-screen (OSMesa) with VTK's charts (vtkChartXY in a
// vtkContextScene) and written as small PNGs, for `gransph report` (the charts are the
// analysis' data, analysis/report/chart.hpp).
#pragma once

#include "analysis/report/chart.hpp"

#include <filesystem>
#include <memory>

namespace gransph::render {

using analysis::Chart;
using analysis::Series;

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
