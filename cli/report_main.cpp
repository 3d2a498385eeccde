// gransph-report: the report on its own (the gransph CLI offers the same as `gransph report`).
#include "options.hpp"

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  CLI::App app{"gransph-report: verification/validation plots and report.md from gransph runs"};
  gransph::analysis::ReportOptions opts;
  gransph::cli::add_report_options(app, opts);
  app.add_flag("-q,--quiet", opts.quiet, "Print nothing but errors");
  CLI11_PARSE(app, argc, argv);
  try {
    return gransph::cli::run_report(opts);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gransph-report: error: %s\n", e.what());
    return 1;
  }
}
