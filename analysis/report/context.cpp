#include "analysis/report/context.hpp"

#include <fmt/format.h>

#include <cstdio>

namespace gransph::analysis {
namespace {

std::string band(const Figure& f) {
  if (f.lo && f.hi) return fmt::format("[{}, {}]", num(*f.lo), num(*f.hi));
  if (f.lo) return fmt::format("≥ {}", num(*f.lo));
  if (f.hi) return fmt::format("≤ {}", num(*f.hi));
  return "–";
}

}  // namespace

std::string Figure::verdict() const {
  if (!std::isfinite(measured)) return "–";
  if (!lo && !hi) return "—";
  const bool ok = (!lo || measured >= *lo) && (!hi || measured <= *hi);
  return ok ? "within" : "**outside**";
}

std::string num(double v, int sig) {
  if (!std::isfinite(v)) return "–";
  return fmt::format("{:.{}g}", v, sig);
}

void ReportContext::say(const std::string& s) const {
  if (!opts.quiet) std::fprintf(stdout, "%s\n", s.c_str()), std::fflush(stdout);
}

void ReportContext::chart(const Chart& c, const std::string& file, const std::string& caption) {
  draw(c, to / file);
  md << fmt::format("![{}]({})\n\n*{}*\n\n", c.title, file, caption);
  say("wrote " + (to / file).string());
}

void ReportContext::figures(const std::vector<Figure>& fs_) {
  if (fs_.empty()) return;
  md << "| run | figure | measured | reference | band | unit | verdict | reference source |\n"
        "|---|---|---|---|---|---|---|---|\n";
  for (const auto& f : fs_) {
    md << fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} |\n", f.run, f.figure, num(f.measured),
                      f.ref ? num(*f.ref) : "–", band(f), f.unit, f.verdict(), f.source.empty() ? "–" : f.source);
    if (f.lo || f.hi) {
      ++n_held;
      if (f.verdict() != "within") ++n_outside;
    }
  }
  md << "\n";
}

void ReportContext::attach(Figure& f, const std::string& case_name) const {
  for (const auto& r : refs) {
    if (r.profile) continue;
    const int ic = r.table.index("case"), ifg = r.table.index("figure"), iv = r.table.index("value"),
              il = r.table.index("lower"), iu = r.table.index("upper"), in = r.table.index("note");
    for (size_t k = 0; k < r.table.rows.size(); ++k) {
      const auto& txt = r.table.text_rows[k];
      if (txt[static_cast<size_t>(ic)] != case_name || txt[static_cast<size_t>(ifg)] != f.figure) continue;
      const auto& row = r.table.rows[k];
      if (std::isfinite(row[static_cast<size_t>(iv)])) f.ref = row[static_cast<size_t>(iv)];
      if (std::isfinite(row[static_cast<size_t>(il)])) f.lo = row[static_cast<size_t>(il)];
      if (std::isfinite(row[static_cast<size_t>(iu)])) f.hi = row[static_cast<size_t>(iu)];
      f.source = r.file.filename().string() + (in >= 0 && !txt[static_cast<size_t>(in)].empty() ? ": " + txt[static_cast<size_t>(in)] : "");
    }
  }
}

void ReportContext::run_table(const std::vector<Run>& runs) {
  md << "| run | case | Δx [mm] | particles | θ [deg] | column L×H [m] | diffusion | η_max / η_min [Pa s] | "
        "simulated [s] | stop | wall [s] | threads |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : runs)
    md << fmt::format("| {} | {} | {} | {} | {} | {} × {} | {} | {} / {} | {} | {} | {} | {} |\n", r.id, r.case_name,
                      num(1e3 * r.dx), r.particles, num(r.theta, 3), num(r.width), num(r.height), r.diffusion,
                      num(r.eta_max, 3), num(r.eta_min, 3), num(r.simulated, 3),
                      r.status == "completed" ? r.stop_reason : r.status, num(r.wall_seconds, 3),
                      r.json.value("threads", 0));
  md << "\n";
}

}  // namespace gransph::analysis
