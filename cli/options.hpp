// The command line's flags for the libraries' plain option structs (cli/ is the one place that
// includes CLI11). Values are validated as they are parsed (CLI::ValidationError, a clear message).
#pragma once

#include <CLI/CLI.hpp>

#include "analysis/report/report.hpp"
#include "analysis/slip/slip.hpp"

#ifdef GRANSPH_HAVE_RENDER
#include "gransph/render/render.hpp"
#endif

namespace gransph::cli {

// `gransph slip`: positional OUTDIR, --threshold, -q/--quiet.
void add_slip_options(CLI::App& cmd, analysis::SlipOptions& opts);

// `gransph report`: positional OUT_DIR... (one or more), --reference FILE (repeatable),
// --to REPORT_DIR (required).
void add_report_options(CLI::App& cmd, analysis::ReportOptions& o);

#ifdef GRANSPH_HAVE_RENDER
// `gransph render`: positional OUTDIR, --field (the fields of gransph/render/fields.hpp, or all),
// --size WxH, --range MIN:MAX, --log, --every N, --mp4, --clip AXIS=VALUE, --slip, --outline,
// --beside OUTDIR2, or --map MAP (the hazard maps, repeatable) with --dem FILE.
void add_render_options(CLI::App& cmd, render::Options& opts);

// `gransph report`'s charts drawn by the renderer (render::ChartWriter), then the report.
int run_report(const analysis::ReportOptions& o);
#endif

}  // namespace gransph::cli
