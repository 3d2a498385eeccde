#include "analysis/report/studies.hpp"

#include "analysis/report/measures.hpp"
#include "reference/analytic.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace gransph::analysis {
namespace {
using Style = Series::Style;
namespace ref = gransph::reference;  // the analytic references, shared with the tests
}  // namespace

// A geostatic column at rest in a box (bed.front_wall): stress against depth from the final frame.
bool geostatic_accepts(const Run& r) { return !shear_accepts(r) && !block_accepts(r) && r.front_wall; }

void geostatic_study(ReportContext& ctx, const std::string& group, const Run& r) {
  const auto frames = list_frames(r);
  if (frames.empty()) return;
  const BedParticles f = read_bed_particles(frames.back().file, r.theta);
  const double rg = r.rho * r.g, H = r.height;
  Chart c{fmt::format("Geostatic column at t = {} s: stress against depth", num(f.time, 3)), "depth below the top H − y₀ [m]",
          "compressive stress [kPa]", {}, {}, {}, true};
  Series sv{"σ_v = −σ_yy (particles)", {}, {}, Style::points, 0}, sh{"σ_h = −σ_xx (particles)", {}, {}, Style::points, 1};
  double ev = 0, eh = 0;
  for (size_t i = 0; i < f.x.size(); ++i) {
    const double d = H - f.x0[i][1];
    sv.x.push_back(d), sv.y.push_back(-f.stress[i][1] / 1e3);
    sh.x.push_back(d), sh.y.push_back(-f.stress[i][0] / 1e3);
    if (d < 0.2 * H || d > 0.8 * H) continue;
    ev = std::max(ev, std::abs(-f.stress[i][1] / (rg * d) - 1));
    eh = std::max(eh, std::abs(-f.stress[i][0] / (r.k0 * rg * d) - 1));
  }
  Series lv{"ρ g depth", {0, H}, {0, rg * H / 1e3}, Style::dashed, 0},
      lh{fmt::format("K₀ ρ g depth, K₀ = {}", num(r.k0, 3)), {0, H}, {0, r.k0 * rg * H / 1e3}, Style::dashed, 1};
  c.series = {sv, lv, sh, lh};
  ctx.chart(c, group + "_stress_depth.png",
            fmt::format("Column {} m × {} m at rest in a box, Δx = {} mm, read from the final VTU. Depth from the "
                    "particles' initial positions (as the verification test).",
                    num(r.width), num(H), num(1e3 * r.dx)));
  ctx.figures({{r.id, "max |σ_v/(ρ g d) − 1|, 0.2H ≤ d ≤ 0.8H", "-", ev, 0.0, std::nullopt, 0.05,
            "docs/method.md §4; 5 % as tests/verification/test_column.cpp"},
           {r.id, "max |σ_h/(K₀ ρ g d) − 1|, 0.2H ≤ d ≤ 0.8H", "-", eh, 0.0, std::nullopt, 0.05, "docs/method.md §4; 5 %"},
           {r.id, "max speed at the end", "m/s", last(r.diag, "max_speed"), 0.0, std::nullopt, 0.01,
            "at rest (elastic settlement only), as the test"}});
}

}  // namespace gransph::analysis
