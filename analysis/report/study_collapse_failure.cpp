#include "analysis/report/studies.hpp"

#include "analysis/report/measures.hpp"
#include "reference/analytic.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

namespace gransph::analysis {
namespace {

using Style = Series::Style;
namespace ref = gransph::reference;  // the analytic references, shared with the tests

// The failure plane at the onset of the collapse (measures.hpp), against the Rankine wedge.
// ε̄_p ≥ 0.05: 25 times the largest elastic shear strain the Bui column holds before it yields
// (√J₂/G on the cone at its base, 670 Pa / 0.32 MPa ≈ 2·10⁻³), so only material that has flowed
// plastically is in the band; and small beside the strains of order 1 of the wedge that slides,
// so the band is caught as it forms, while the initial positions still describe it.
void onset_failure(ReportContext& ctx, const Run& r, int colour, Chart& dep, std::vector<Figure>& fig) {
  const double threshold = 0.05, beta = ref::rankine_active_angle(r.phi);
  const FailurePlane onset = onset_failure_plane(r, threshold);
  Series band{fmt::format("{}: failure plane at the onset (ε̄_p ≥ {}, t = {} s)", r.name, num(threshold),
                          num(onset.time, 3)), {}, {}, Style::points, colour};
  for (const auto& [x, y] : onset.edge) band.x.push_back(x), band.y.push_back(y);
  if (!band.x.empty()) dep.series.push_back(band);
  Figure fo{r.id, fmt::format("failure plane angle from the horizontal at the onset (ε̄_p ≥ {})", num(threshold)),
            "deg", onset.angle};
  ctx.attach(fo, r.case_name);
  if (!fo.ref) fo = Figure{r.id, fo.figure, "deg", onset.angle, beta, beta - 5, beta + 5, "Rankine 45° + φ/2, ±5°"};
  fig.push_back(fo);
  fig.push_back({r.id, fmt::format("time at which the band ε̄_p ≥ {} first crosses the column (the onset)", num(threshold)),
                 "s", onset.time});
  fig.push_back({r.id, fmt::format("rms distance of that band's back edge from its fitted line (Δx = {} mm)",
                                   num(1e3 * r.dx)), "m", onset.rms_distance});
}

}  // namespace

// The Bui column alone: the failure line (the right edge of the unmoved region, in the initial
// configuration) of the final dead zone and the failure plane at the onset, against the Rankine wedge.
void bui_failure_lines(ReportContext& ctx, const std::vector<Run>& runs, Chart& dep, std::vector<Figure>& fig) {
  for (size_t k = 0; k < runs.size(); ++k) {
    const Run& r = runs[k];
    const auto frames = list_frames(r);
    if (frames.empty()) continue;
    const BedParticles f = read_bed_particles(frames.back().file, r.theta);
    const int nb = static_cast<int>(std::lround(r.height / r.dx));
    // The failure line at a displacement threshold: per initial-height bin, the largest initial x
    // of the particles that moved less than thr; its angle from a straight fit over 0.1H..0.9H.
    auto failure = [&](double thr, Series& line) {
      std::vector<double> edge(static_cast<size_t>(nb), -1.0);
      for (size_t i = 0; i < f.x.size(); ++i) {
        const double d = std::hypot(f.x[i][0] - f.x0[i][0], f.x[i][1] - f.x0[i][1]);
        const int b = std::clamp(static_cast<int>(f.x0[i][1] / r.dx), 0, nb - 1);
        if (d < thr) edge[static_cast<size_t>(b)] = std::max(edge[static_cast<size_t>(b)], f.x0[i][0]);
      }
      std::vector<std::array<double, 2>> points;
      for (int b = 0; b < nb; ++b) {
        const double y = (b + 0.5) * r.dx, e = edge[static_cast<size_t>(b)];
        if (e < 0) continue;
        line.x.push_back(e), line.y.push_back(y);
        points.push_back({e, y});
      }
      return fit_edge_line(points, r.height).angle;
    };
    Series line{r.name + ": final dead zone's edge (moved < 5 % H)", {}, {}, Style::points, static_cast<int>(k)},
        unused;
    const double angle = failure(0.05 * r.height, line), angle20 = failure(0.2 * r.height, unused);
    dep.series.push_back(line);
    const double beta = ref::rankine_active_angle(r.phi), x_toe = r.width;
    if (k + 1 == runs.size())
      dep.series.push_back({fmt::format("Rankine active wedge, 45° + φ/2 = {}°", num(beta, 3)),
                            {x_toe, x_toe - r.height / std::tan(beta * ref::degree)}, {0.0, r.height}, Style::dashed, 8});
    Figure fa{r.id, "failure line angle from the horizontal: final dead zone (moved < 5 % H)", "deg", angle};
    ctx.attach(fa, r.case_name);
    if (!fa.ref) fa = Figure{r.id, fa.figure, "deg", angle, beta, beta - 5, beta + 5, "Rankine 45° + φ/2, ±5°"};
    fig.push_back(fa);
    fig.push_back({r.id, "failure line angle: final dead zone (moved < 20 % H)", "deg", angle20});
    onset_failure(ctx, r, static_cast<int>(runs.size() + k), dep, fig);  // markers in a colour of their own
  }
  dep.series.push_back({"initial column", {0, runs[0].width, runs[0].width}, {runs[0].height, runs[0].height, 0},
                        Style::dashed, 8});
}

}  // namespace gransph::analysis
