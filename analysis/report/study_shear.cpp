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

// Simple shear (setup simple_shear): shear.csv against the elastic–perfectly plastic curve.
bool shear_accepts(const Run& r) { return r.setup == "simple_shear"; }

void shear_study(ReportContext& ctx, const std::string& group, const std::vector<Run>& runs) {
  Chart c{"Simple shear: block-averaged shear stress against shear strain", "shear strain γ [%]",
          "shear stress τ_xy [kPa]", {}, {}, {}, true};
  std::vector<Figure> fig;
  int colour = 0;
  for (const auto& r : runs) {
    if (r.shear.empty()) continue;
    const double G = r.E / (2 * (1 + r.nu)), a = ref::drucker_prager_alpha(r.phi), p = r.shear_pressure, k0 = r.shear_k0;
    const double kappa = ref::drucker_prager_kappa(r.cohesion, r.phi);
    const double tau_y = ref::simple_shear_yield_k0(a, kappa, p, k0);  // k0 = 1: κ + 3α_φ p₀
    const auto gam = r.shear.column("shear_strain"), tau = r.shear.column("shear_stress"),
               ep = r.shear.column("plastic_strain");
    Series meas{fmt::format("{} (φ {}°, K₀ {}, {})", r.name, num(r.phi, 3), num(k0, 2), r.diffusion), {}, {},
                Style::points, colour};
    for (size_t i = 0; i < gam.size(); ++i) meas.x.push_back(100 * gam[i]), meas.y.push_back(tau[i] / 1e3);
    Series exact{fmt::format("bilinear: G γ ≤ τ_y = {} Pa", num(tau_y, 5)), {}, {}, Style::dashed, colour};
    const double gmax = gam.back();
    for (double gg : {0.0, tau_y / G, gmax}) exact.x.push_back(100 * gg), exact.y.push_back(std::min(G * gg, tau_y) / 1e3);
    c.series.push_back(meas);
    if (std::none_of(c.series.begin(), c.series.end() - 1, [&](const Series& s) { return s.label == exact.label; }))
      c.series.push_back(exact);
    ++colour;
    // G from the first elastic row.
    size_t i1 = 1;
    while (i1 < gam.size() && gam[i1] <= 0) ++i1;
    if (i1 < gam.size()) fig.push_back({r.id, "G (τ/γ, first step)", "MPa", tau[i1] / gam[i1] / 1e6, G / 1e6,
                                        0.99 * G / 1e6, 1.01 * G / 1e6, "docs/method.md §1, 1 % (as the verification test)"});
    if (k0 == 1.0) {
      fig.push_back({r.id, "τ at γ = " + num(100 * gmax, 2) + " %", "Pa", tau.back(), tau_y, 0.99 * tau_y,
                     1.01 * tau_y, "cases/reference/README.md: τ_y = 3 α_φ p₀, 1 %"});
    } else {
      // First yield lies between two output rows: the first plastic row must be the first past γ_y.
      size_t iy = 0;
      while (iy < ep.size() && ep[iy] <= 0) ++iy;
      const double gamma_y = tau_y / G, step = gam.size() > 1 ? gam[1] - gam[0] : 0.0;
      if (iy < ep.size())
        fig.push_back({r.id, "γ of the first plastic output row", "%", 100 * gam[iy], 100 * gamma_y, 100 * gamma_y,
                       100 * (gamma_y + step), "cases/reference/README.md γ_y = τ_y/G, τ_y = √((κ − α_φ I₁)² − J₂,₀); one output step"});
      if (iy > 0 && iy < ep.size())
        fig.push_back({r.id, "τ at the last elastic output row / (G γ)", "-", tau[iy - 1] / (G * gam[iy - 1]), 1.0,
                       0.99, 1.01, "elastic up to γ_y, 1 %"});
      fig.push_back({r.id, "τ at γ = " + num(100 * gmax, 2) + " %", "Pa", tau.back(), tau_y, tau_y,
                     ref::cone_sqrt_J2(a, kappa, ref::k0_state_I1(p, k0)),
                     "on the cone: between τ_y and 3 α_φ p_mean"});
    }
  }
  if (c.series.empty()) return;
  ctx.chart(c, group + "_tau_gamma.png",
            "Markers: gransph (shear.csv); dashed: the analytical elastic–perfectly plastic curve for the same "
            "parameters (docs/method.md §5). The run with diffusion `dp` lies on the one without: in homogeneous shear "
            "∇²u = 0.");
  ctx.figures(fig);
}

}  // namespace gransph::analysis
