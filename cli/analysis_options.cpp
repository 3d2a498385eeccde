// The flags of `gransph slip` and `gransph report` (CLI11), and the report with its charts.
#include "options.hpp"

#include "reference/slip.hpp"

#ifdef GRANSPH_HAVE_RENDER
#include "gransph/render/charts.hpp"
#endif

#include <fmt/format.h>

namespace gransph::cli {

void add_slip_options(CLI::App& cmd, analysis::SlipOptions& opts) {
  cmd.add_option("OUTDIR", opts.out_dir, "A run's output folder, 2D or 3D (holds <case>.pvd and frames/)")->required();
  cmd.add_option("--threshold", opts.threshold,
                 "plastic-strain iso-value (default: the run's case.slip_threshold, else " +
                     fmt::format("{:g}", reference::default_slip_threshold) + ")")
      ->check(CLI::PositiveNumber)
      ->type_name("EPS");
  cmd.add_flag("-q,--quiet", opts.quiet, "print nothing on success");
}

void add_report_options(CLI::App& cmd, analysis::ReportOptions& o) {
  cmd.add_option("OUT_DIR", o.run_dirs, "Runs' output folders (grouped into studies by their parent folder)")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd.add_option("--reference", o.reference_files, "A reference CSV (cases/reference/*.csv); repeatable")
      ->check(CLI::ExistingFile);
  cmd.add_option("--to", o.to_dir, "Folder for report.md and its PNGs (created)")->required();
}

#ifdef GRANSPH_HAVE_RENDER
int run_report(const analysis::ReportOptions& o) {
  render::ChartWriter charts;
  return analysis::run_report(o, [&](const analysis::Chart& c, const std::filesystem::path& png) { charts.write(c, png); });
}
#endif

}  // namespace gransph::cli
