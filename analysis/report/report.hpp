// gransph::analysis report — verification and validation figures and a report.md from runs'
// output folders (run.json, diagnostics.csv, deposit_profile.csv, shear.csv, the VTU frames)
// and reference CSVs (cases/reference/*.csv). The charts are plain data (chart.hpp); the caller
// draws them (the renderer's render::ChartWriter) through the sink.
//
// Runs are grouped into studies by the name of the folder that holds them
// (OUT/<group>/<run>): each study gets its charts and a table of measured figures beside their
// reference values and the band each is held to. Reference CSV formats: cases/reference/README.md.
#pragma once

#include "analysis/report/chart.hpp"

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace gransph::analysis {

struct ReportOptions {
  std::vector<std::string> run_dirs;         // runs' output folders
  std::vector<std::string> reference_files;  // reference CSVs ('# source:' header comment)
  std::string to_dir;                        // where report.md and the PNGs go (created)
  bool quiet = false;
};

// Draws a chart into a PNG file (whole or not at all); throws std::runtime_error on failure.
using ChartSink = std::function<void(const Chart&, const std::filesystem::path& png)>;

// Writes REPORT_DIR/report.md (and measured.md), its charts through `draw`; returns 0. Throws
// std::runtime_error with one clear line (naming the file and what is wrong) on failure.
int run_report(const ReportOptions& o, const ChartSink& draw);

}  // namespace gransph::analysis
