// What every study of the report writes into: the Markdown, the charts (drawn by the caller's
// sink) and the figures held to a band.
#pragma once

#include "analysis/report/chart.hpp"
#include "analysis/report/report.hpp"
#include "analysis/report/run_data.hpp"

#include <cmath>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace gransph::analysis {

// A measured figure beside its reference and band.
struct Figure {
  std::string run, figure, unit;
  double measured = NAN;
  std::optional<double> ref, lo, hi;
  std::string source;
  Figure(std::string run_, std::string figure_, std::string unit_, double measured_,
         std::optional<double> ref_ = std::nullopt, std::optional<double> lo_ = std::nullopt,
         std::optional<double> hi_ = std::nullopt, std::string source_ = "")
      : run(std::move(run_)), figure(std::move(figure_)), unit(std::move(unit_)), measured(measured_),
        ref(ref_), lo(lo_), hi(hi_), source(std::move(source_)) {}
  std::string verdict() const;  // "within", "**outside**", "—" (no band) or "–" (no value)
};

// A number with `sig` significant digits; "–" when not finite.
std::string num(double v, int sig = 4);

struct ReportContext {
  const ReportOptions& opts;
  ChartSink draw;
  std::filesystem::path to;
  std::ostringstream md;
  std::vector<Reference> refs;
  int n_outside = 0, n_held = 0;

  ReportContext(const ReportOptions& o, ChartSink sink) : opts(o), draw(std::move(sink)), to(o.to_dir) {}

  void say(const std::string& s) const;
  // Draws `c` into to/file and links it from the Markdown with its caption.
  void chart(const Chart& c, const std::string& file, const std::string& caption);
  // The figures as a table, counting those held to a band and those outside it.
  void figures(const std::vector<Figure>& fs);
  // The reference figure (cases/reference/*.csv, named-figure form) for this case and figure.
  void attach(Figure& f, const std::string& case_name) const;
  // One row per run: what ran.
  void run_table(const std::vector<Run>& runs);
};

}  // namespace gransph::analysis
