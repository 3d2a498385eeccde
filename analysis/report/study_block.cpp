#include "analysis/report/studies.hpp"

#include "analysis/report/measures.hpp"
#include "reference/analytic.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace gransph::analysis {
namespace {
using Style = Series::Style;
namespace ref = gransph::reference;  // the analytic references, shared with the tests

// The disconnected share of a block's flowing interior in one frame (flow-law issue, part 5: below
// 5 %, for both pressure modes): flowing above twice the rest speed, more than 2h below the surface,
// σ = 0 within the stress-free test's 1e-9 K (diagnostics.hpp).
double disconnected_share(const Run& r, const BedParticles& f) {
  const double flowing_speed = 2.0 * r.json.at("case").at("case").value("rest_speed", 0.005);  // read_run checked both
  const double K = r.E / (3.0 * (1.0 - 2.0 * r.nu));
  return interior_disconnected_share(f, r.h, r.dx, 2.0 * r.h, flowing_speed, 1e-9 * K);
}

// Those shares over time, a series per run, and each run's largest from 0.1 s on as a figure.
void disconnected_chart(ReportContext& ctx, const std::string& group,
                        const std::vector<std::pair<const Run*, Series>>& shares) {
  Chart c{"Block on an inclined bed: disconnected share of the flowing interior", "time [s]",
          "share of the flowing particles > 2h below the surface without stress [-]", {}, {}, {}, true, false};
  std::vector<Figure> fig;
  for (const auto& [r, s] : shares) {
    if (s.x.empty()) continue;
    double worst = NAN;
    for (std::size_t k = 0; k < s.x.size(); ++k)
      if (s.x[k] >= 0.1) worst = std::isfinite(worst) ? std::max(worst, s.y[k]) : s.y[k];
    c.series.push_back(s);
    fig.push_back({r->id, "largest disconnected share of the flowing interior (> 2h below the surface), t ≥ 0.1 s", "-",
                   worst, std::nullopt, 0.0, 0.05, "flow-law issue, part 5: fewer than 5 %"});
  }
  if (c.series.empty()) return;
  ctx.chart(c, group + "_disconnected.png",
            "Among the block's flowing particles (|u| above twice the rest speed) more than 2h below the free "
            "surface, the share that carries no stress (σ = 0: the state pressure's disconnected particles, the "
            "rate pressure's cut ones), frame by frame.");
  ctx.figures(fig);
}

// A sliding block's acceleration and the friction its base carries, against a rigid Coulomb block
// or, when the material is weaker than the bed (`mu_material`), the material's simple-shear
// strength. For μ(I) no band: the law bounds τ/p (docs/method.md M32), and p ≠ σ_n in a layer
// that stretches as it slides.
void sliding_figures(std::vector<Figure>& fig, const Run& r, double a_fit, double a_rigid,
                     std::optional<double> mu_material) {
  if (!mu_material) {
    fig.push_back({r.id, "acceleration (fit d = a t²/2)", "m/s²", a_fit, a_rigid, 0.95 * a_rigid, 1.05 * a_rigid,
                   "rigid Coulomb block g(sin θ − cos θ tan δ), ±5 %"});
    return;
  }
  const double mu_fit = ref::sliding_friction(r.g, r.theta, a_fit);  // (g sin θ − a)/(g cos θ)
  const std::string base = "friction carried by the flowing base, (g sin θ − a)/(g cos θ)";
  if (r.model == "mu_i") {
    fig.push_back({r.id, "acceleration (fit d = a t²/2)", "m/s²", a_fit});
    fig.push_back({r.id, base, "-", mu_fit, std::nullopt, std::nullopt, std::nullopt,
                   fmt::format("μ(I) bounds τ/p to [{}, {}], not τ/σ_n", num(std::tan(r.phi * ref::degree), 3),
                               num(std::tan(r.phi2 * ref::degree), 3))});
    return;
  }
  fig.push_back({r.id, "acceleration (fit d = a t²/2)", "m/s²", a_fit, a_rigid, 0.9 * a_rigid, 1.1 * a_rigid,
                 fmt::format("g(sin θ − cos θ μ), μ = 3α_φ + κ/p = {} < tan δ: the block shears at its base "
                             "in the material; ±10 %", num(*mu_material, 3))});
  fig.push_back({r.id, base, "-", mu_fit, *mu_material, 0.95 * *mu_material, 1.05 * *mu_material,
                 "3α_φ + κ/p, the material's simple-shear strength; ±5 %"});
}
}  // namespace

// A block on an inclined bed (cases named block_slope*): its centre of mass against a Coulomb block.
bool block_accepts(const Run& r) { return !shear_accepts(r) && r.case_name.rfind("block_slope", 0) == 0; }

void block_study(ReportContext& ctx, const std::string& group, const std::vector<Run>& runs) {
  Chart c{"Block on an inclined bed: centre-of-mass displacement along the bed", "time [s]",
          "mean (centre-of-mass) displacement along the bed [m]", {}, {}, {}, true, true};
  std::vector<Figure> fig;
  std::vector<std::pair<const Run*, Series>> shares;  // the disconnected share, from the same frames
  int colour = 0;
  for (const auto& r : runs) {
    const auto frames = list_frames(r);
    if (frames.empty()) continue;
    Series s{fmt::format("{}: θ = {}°, δ = {}°", r.name, num(r.theta, 3), num(r.bed_friction, 3)), {}, {}, Style::line, colour};
    Series& ds = shares.emplace_back(&r, Series{fmt::format("{}: {}, {} pressure, E = {} MPa", r.name, r.model,
                                                            r.pressure, num(r.E / 1e6, 3)),
                                                {}, {}, Style::line, colour}).second;
    double st4 = 0, sdt2 = 0, rear = 0;
    for (const auto& fr : frames) {
      const BedParticles f = read_bed_particles(fr.file, r.theta);
      if (const double share = disconnected_share(r, f); std::isfinite(share))
        ds.x.push_back(fr.timestep), ds.y.push_back(share);
      double med = 0;  // the mean: the centre of mass (equal masses), set by the bed force alone
      std::vector<double> back;
      for (size_t i = 0; i < f.x.size(); ++i) {
        med += f.x[i][0] - f.x0[i][0];
        if (f.x0[i][0] < 0.5 * r.width) back.push_back(f.x[i][0] - f.x0[i][0]);
      }
      med /= static_cast<double>(f.x.size());
      std::nth_element(back.begin(), back.begin() + static_cast<long>(back.size() / 2), back.end());
      rear = back.empty() ? NAN : back[back.size() / 2];
      s.x.push_back(fr.timestep), s.y.push_back(med);
      st4 += std::pow(fr.timestep, 4), sdt2 += med * fr.timestep * fr.timestep;
    }
    // The base gives way where it is weakest: at the bed (tan δ) or in the material just above it,
    // whose strength in simple shear along the bed is κ + 3α_φ p (docs/method.md §5, ψ = 0), i.e. a
    // friction coefficient 3α_φ + κ/p with p the mean base pressure ρ g cos θ H.
    const double p_base = r.rho * r.g * std::cos(r.theta * ref::degree) * r.height;
    const double mu_material = ref::base_shear_friction(ref::drucker_prager_alpha(r.phi),
                                                        ref::drucker_prager_kappa(r.cohesion, r.phi), p_base);
    const double mu_bed = std::tan(r.bed_friction * ref::degree);
    const bool material_limited = mu_material < mu_bed;
    const double mu = std::min(mu_bed, mu_material);
    const double a_rigid = ref::sliding_acceleration(r.g, r.theta, mu);
    Series rigid{fmt::format("{}: a = {} m/s²", material_limited ? "sliding on its own base" : "rigid block",
                             num(std::max(0.0, a_rigid), 3)), {}, {}, Style::dashed, colour};
    for (double t : s.x) rigid.x.push_back(t), rigid.y.push_back(0.5 * std::max(0.0, a_rigid) * t * t);
    c.series.push_back(s);
    c.series.push_back(rigid);
    ++colour;
    if (a_rigid <= 0) {
      const double creep = s.y.back() - interp(s.x, s.y, 0.5 * s.x.back());
      fig.push_back({r.id, "median displacement of the rear half at the end", "m", rear, 0.0, -0.5 * r.dx,
                     0.5 * r.dx, "no sliding below δ: |d| ≤ Δx/2"});
      fig.push_back({r.id, fmt::format("centre-of-mass creep from t = {} s to the end", num(0.5 * s.x.back(), 3)),
                     "m", creep, 0.0, -0.1 * r.dx, 0.1 * r.dx, "no creep: |Δd| ≤ Δx/10"});
      fig.push_back({r.id, "centre-of-mass displacement at the end", "m", s.y.back()});
      fig.push_back({r.id, "front runout at the end", "m", last(r.diag, "runout")});
      fig.push_back({r.id, "max speed at the end", "m/s", last(r.diag, "max_speed"), 0.0, std::nullopt, 0.01, "at rest"});
    } else {
      const double a_fit = st4 > 0 ? 2 * sdt2 / st4 : NAN;
      sliding_figures(fig, r, a_fit, a_rigid, material_limited ? std::optional<double>(mu_material) : std::nullopt);
      fig.push_back({r.id, "front runout at the end", "m", last(r.diag, "runout"), std::nullopt, std::nullopt,
                     std::nullopt, ""});
      fig.push_back({r.id, "max height at the end / initial", "-", last(r.diag, "max_height") / r.height,
                     std::nullopt, std::nullopt, std::nullopt, ""});
    }
  }
  ctx.chart(c, group + "_displacement.png",
            "Mean along-bed displacement of the block's particles (its centre of mass; from the VTU frames) "
            "against a Coulomb block on a bed of friction angle δ (dashed): whatever the block does inside, "
            "momentum balance gives its centre of mass that acceleration while its whole base slides.");
  ctx.figures(fig);
  disconnected_chart(ctx, group, shares);
}

}  // namespace gransph::analysis
