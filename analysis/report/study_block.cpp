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

// A block on an inclined bed (cases named block_slope*): its centre of mass against a Coulomb block.
bool block_accepts(const Run& r) { return !shear_accepts(r) && r.case_name.rfind("block_slope", 0) == 0; }

void block_study(ReportContext& ctx, const std::string& group, const std::vector<Run>& runs) {
  Chart c{"Block on an inclined bed: centre-of-mass displacement along the bed", "time [s]",
          "mean (centre-of-mass) displacement along the bed [m]", {}, {}, {}, true, true};
  std::vector<Figure> fig;
  int colour = 0;
  for (const auto& r : runs) {
    const auto frames = list_frames(r);
    if (frames.empty()) continue;
    Series s{fmt::format("{}: θ = {}°, δ = {}°", r.name, num(r.theta, 3), num(r.bed_friction, 3)), {}, {}, Style::line, colour};
    double st4 = 0, sdt2 = 0, rear = 0;
    for (const auto& fr : frames) {
      const BedParticles f = read_bed_particles(fr.file, r.theta);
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
      if (material_limited) {
        fig.push_back({r.id, "acceleration (fit d = a t²/2)", "m/s²", a_fit, a_rigid, 0.9 * a_rigid, 1.1 * a_rigid,
                       fmt::format("g(sin θ − cos θ μ), μ = 3α_φ + κ/p = {} < tan δ: the block shears at its base "
                                   "in the material; ±10 %", num(mu_material, 3))});
        // The friction the flowing base carries, from the same fit: μ = (g sin θ − a)/(g cos θ).
        const double mu_fit = ref::sliding_friction(r.g, r.theta, a_fit);
        fig.push_back({r.id, "friction carried by the flowing base, (g sin θ − a)/(g cos θ)", "-", mu_fit, mu_material,
                       0.95 * mu_material, 1.05 * mu_material,
                       "3α_φ + κ/p, the material's simple-shear strength; ±5 % (issue 10)"});
      } else
        fig.push_back({r.id, "acceleration (fit d = a t²/2)", "m/s²", a_fit, a_rigid, 0.95 * a_rigid, 1.05 * a_rigid,
                       "rigid Coulomb block g(sin θ − cos θ tan δ), ±5 %"});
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
}

}  // namespace gransph::analysis
