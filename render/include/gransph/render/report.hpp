// gransph::render report — verification and validation plots (PNG) and a report.md from runs'
// output folders (run.json, diagnostics.csv, deposit_profile.csv, shear.csv, the VTU frames)
// and reference CSVs (cases/reference/*.csv). Off-screen (OSMesa), no X server needed.
//
// Runs are grouped into studies by the name of the folder that holds them
// (OUT/<group>/<run>): each study gets its charts and a table of measured figures beside their
// reference values and the band each is held to. Reference CSV formats: cases/reference/README.md.
#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace gransph::render {

struct ReportOptions {
  std::vector<std::string> run_dirs;         // runs' output folders
  std::vector<std::string> reference_files;  // reference CSVs ('# source:' header comment)
  std::string to_dir;                        // where report.md and the PNGs go (created)
  bool quiet = false;
};

// Positional OUT_DIR... (one or more), --reference FILE (repeatable), --to REPORT_DIR (required).
void add_report_options(CLI::App& cmd, ReportOptions& o);

// Writes REPORT_DIR/report.md and its PNGs; returns 0. Throws std::runtime_error with one clear
// line (naming the file and what is wrong) on failure.
int run_report(const ReportOptions& o);

}  // namespace gransph::render
