// gransph::render::run_report — studies (runs grouped by folder) in, charts and report.md out.
#include "gransph/render/report.hpp"

#include "report_data.hpp"
#include "report_measures.hpp"
#include "report_plot.hpp"
#include "reference/analytic.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numeric>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace fs = std::filesystem;

namespace gransph::render {
namespace {

constexpr double deg = M_PI / 180;
using Style = Series::Style;
namespace ref = gransph::reference;  // the analytic references, shared with the tests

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
  std::string verdict() const {
    if (!std::isfinite(measured)) return "–";
    if (!lo && !hi) return "—";
    const bool ok = (!lo || measured >= *lo) && (!hi || measured <= *hi);
    return ok ? "within" : "**outside**";
  }
};

std::string num(double v, int sig = 4) {
  if (!std::isfinite(v)) return "–";
  return fmt::format("{:.{}g}", v, sig);
}

std::string band(const Figure& f) {
  if (f.lo && f.hi) return fmt::format("[{}, {}]", num(*f.lo), num(*f.hi));
  if (f.lo) return fmt::format("≥ {}", num(*f.lo));
  if (f.hi) return fmt::format("≤ {}", num(*f.hi));
  return "–";
}

double last(const Table& t, const std::string& col) {
  if (t.empty() || t.index(col) < 0) return NAN;
  return t.rows.back()[static_cast<size_t>(t.index(col))];
}

double interp(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
  if (xs.empty()) return NAN;
  if (x <= xs.front()) return ys.front();
  if (x >= xs.back()) return ys.back();
  const auto it = std::upper_bound(xs.begin(), xs.end(), x);
  const size_t i = static_cast<size_t>(it - xs.begin());
  const double w = (x - xs[i - 1]) / (xs[i] - xs[i - 1]);
  return ys[i - 1] * (1 - w) + ys[i] * w;
}

// Profile height at x, zero beyond the profile's last bin (no material there).
double profile_at(const Table& p, double x) {
  const auto xs = p.column("x"), hs = p.column("height");
  if (xs.empty() || x > xs.back() + 1e-12) return 0.0;
  return interp(xs, hs, x);
}

// Relative pressure noise: rms of (p_a − mean of its neighbours within 1.6 Δx) over the rms of p.
double pressure_noise(const Frame& f, double dx) {
  const double r = 1.6 * dx, r2 = r * r;
  std::unordered_map<long long, std::vector<size_t>> cells;
  auto key = [&](double x, double y) {
    return (static_cast<long long>(std::floor(x / r)) << 32) ^ (static_cast<long long>(std::floor(y / r)) & 0xffffffff);
  };
  for (size_t i = 0; i < f.x.size(); ++i) cells[key(f.x[i][0], f.x[i][1])].push_back(i);
  double num2 = 0, den2 = 0;
  long n = 0;
  for (size_t i = 0; i < f.x.size(); ++i) {
    double sum = 0;
    int cnt = 0;
    const long long cx = static_cast<long long>(std::floor(f.x[i][0] / r)), cy = static_cast<long long>(std::floor(f.x[i][1] / r));
    for (long long a = cx - 1; a <= cx + 1; ++a)
      for (long long b = cy - 1; b <= cy + 1; ++b) {
        auto it = cells.find((a << 32) ^ (b & 0xffffffff));
        if (it == cells.end()) continue;
        for (size_t j : it->second) {
          if (j == i) continue;
          const double ddx = f.x[j][0] - f.x[i][0], ddy = f.x[j][1] - f.x[i][1];
          if (ddx * ddx + ddy * ddy < r2) sum += f.pressure[j], ++cnt;
        }
      }
    if (cnt < 5) continue;  // free surface and isolated particles: no fair neighbour mean
    const double d = f.pressure[i] - sum / cnt;
    num2 += d * d, den2 += f.pressure[i] * f.pressure[i], ++n;
  }
  return n > 0 && den2 > 0 ? std::sqrt(num2 / den2) : NAN;
}

const FrameRef* nearest_frame(const std::vector<FrameRef>& frames, double t) {
  const FrameRef* best = nullptr;
  for (const auto& f : frames)
    if (!best || std::abs(f.time - t) < std::abs(best->time - t)) best = &f;
  return best;
}

struct Report {
  const ReportOptions& opts;
  fs::path to;
  ChartWriter charts;
  std::ostringstream md;
  std::vector<Reference> refs;
  int n_outside = 0, n_held = 0;

  explicit Report(const ReportOptions& o) : opts(o), to(o.to_dir) {}

  void say(const std::string& s) const {
    if (!opts.quiet) std::fprintf(stdout, "%s\n", s.c_str()), std::fflush(stdout);
  }

  void chart(const Chart& c, const std::string& file, const std::string& caption) {
    charts.write(c, to / file);
    md << fmt::format("![{}]({})\n\n*{}*\n\n", c.title, file, caption);
    say("wrote " + (to / file).string());
  }

  void figures(const std::vector<Figure>& fs_) {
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

  // Reference figures (cases/reference/*.csv, named-figure form) for this case and figure.
  void attach(Figure& f, const std::string& case_name) const {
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

  // ---------------------------------------------------------------- simple shear
  void shear_study(const std::string& group, const std::vector<Run>& runs) {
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
    chart(c, group + "_tau_gamma.png",
          "Markers: gransph (shear.csv); dashed: the analytical elastic–perfectly plastic curve for the same "
          "parameters (docs/method.md §5). The run with diffusion `dp` lies on the one without: in homogeneous shear "
          "∇²u = 0.");
    figures(fig);
  }

  // ---------------------------------------------------------------- geostatic column
  void geostatic_study(const std::string& group, const Run& r) {
    const auto frames = list_frames(r);
    if (frames.empty()) return;
    const Frame f = read_frame_full(frames.back().file, r.theta);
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
    chart(c, group + "_stress_depth.png",
          fmt::format("Column {} m × {} m at rest in a box, Δx = {} mm, read from the final VTU. Depth from the "
                      "particles' initial positions (as the verification test).",
                      num(r.width), num(H), num(1e3 * r.dx)));
    figures({{r.id, "max |σ_v/(ρ g d) − 1|, 0.2H ≤ d ≤ 0.8H", "-", ev, 0.0, std::nullopt, 0.05,
              "docs/method.md §4; 5 % as tests/verification/test_column.cpp"},
             {r.id, "max |σ_h/(K₀ ρ g d) − 1|, 0.2H ≤ d ≤ 0.8H", "-", eh, 0.0, std::nullopt, 0.05, "docs/method.md §4; 5 %"},
             {r.id, "max speed at the end", "m/s", last(r.diag, "max_speed"), 0.0, std::nullopt, 0.01,
              "at rest (elastic settlement only), as the test"}});
  }

  // ---------------------------------------------------------------- block on a slope
  void block_study(const std::string& group, const std::vector<Run>& runs) {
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
        const Frame f = read_frame_full(fr.file, r.theta);
        double med = 0;  // the mean: the centre of mass (equal masses), set by the bed force alone
        std::vector<double> back;
        for (size_t i = 0; i < f.x.size(); ++i) {
          med += f.x[i][0] - f.x0[i][0];
          if (f.x0[i][0] < 0.5 * r.width) back.push_back(f.x[i][0] - f.x0[i][0]);
        }
        med /= static_cast<double>(f.x.size());
        std::nth_element(back.begin(), back.begin() + static_cast<long>(back.size() / 2), back.end());
        rear = back.empty() ? NAN : back[back.size() / 2];
        s.x.push_back(fr.time), s.y.push_back(med);
        st4 += std::pow(fr.time, 4), sdt2 += med * fr.time * fr.time;
      }
      // The base gives way where it is weakest: at the bed (tan δ) or in the material just above it,
      // whose strength in simple shear along the bed is κ + 3α_φ p (docs/method.md §5, ψ = 0), i.e. a
      // friction coefficient 3α_φ + κ/p with p the mean base pressure ρ g cos θ H.
      const double p_base = r.rho * r.g * std::cos(r.theta * deg) * r.height;
      const double mu_material = ref::base_shear_friction(ref::drucker_prager_alpha(r.phi),
                                                          ref::drucker_prager_kappa(r.cohesion, r.phi), p_base);
      const double mu_bed = std::tan(r.bed_friction * deg);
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
    chart(c, group + "_displacement.png",
          "Mean along-bed displacement of the block's particles (its centre of mass; from the VTU frames) "
          "against a Coulomb block on a bed of friction angle δ (dashed): whatever the block does inside, "
          "momentum balance gives its centre of mass that acceleration while its whole base slides.");
    figures(fig);
  }

  // ---------------------------------------------------------------- collapses
  // The stress-free fraction of the flowing material (diagnostics.csv; runs written before it have
  // no such column and are left out): a chart against time, and its time average over the flow.
  void stress_free_study(const std::string& group, const std::vector<Run>& runs, std::vector<Figure>& fig) {
    Chart c{"Stress-free fraction of the flowing material against time", "time [s]",
            "flowing particles without stress (tension cut-off) [-]", {}, {}, {}, true};
    for (size_t k = 0; k < runs.size(); ++k) {
      const Run& r = runs[k];
      if (r.diag.index("stress_free_fraction") < 0) continue;
      // An empty cell (nothing flows) breaks the line (VTK's line plots skip NaN points).
      Series s{r.name, r.diag.column("time"), r.diag.column("stress_free_fraction"), Style::line, static_cast<int>(k)};
      if (std::none_of(s.y.begin(), s.y.end(), [](double f) { return std::isfinite(f); })) continue;
      c.series.push_back(s);
      const auto [t0, t1] = flowing_phase(r.diag);
      fig.push_back({r.id, fmt::format("stress-free fraction of the flowing material: time average over the flow "
                                       "(t = {}–{} s)", num(t0, 3), num(t1, 3)),
                     "-", time_average(r.diag, "stress_free_fraction", t0, t1)});
    }
    if (c.series.empty()) return;
    c.y_range = std::make_pair(0.0, 1.0);
    chart(c, group + "_stress_free.png",
          "Among the particles faster than 2 × case.rest_speed, the fraction whose stress the tension cut-off has "
          "removed (I₁ at the apex of the cone, κ/α_φ; diagnostics.csv). The tables average it over the flow: "
          "from the first to the last output at which the kinetic energy is at least 1 % of its peak. Gaps: "
          "nothing flows; late in a run, with a handful of particles flowing, the fraction jumps (one: 0 or 1).");
  }

  // The failure plane at the onset of the collapse (report_measures.hpp), against the Rankine wedge.
  // ε̄_p ≥ 0.05: 25 times the largest elastic shear strain the Bui column holds before it yields
  // (√J₂/G on the cone at its base, 670 Pa / 0.32 MPa ≈ 2·10⁻³), so only material that has flowed
  // plastically is in the band; and small beside the strains of order 1 of the wedge that slides,
  // so the band is caught as it forms, while the initial positions still describe it.
  void onset_failure(const Run& r, int colour, Chart& dep, std::vector<Figure>& fig) {
    const double threshold = 0.05, beta = ref::rankine_active_angle(r.phi);
    const FailurePlane onset = onset_failure_plane(r, threshold);
    Series band{fmt::format("{}: failure plane at the onset (ε̄_p ≥ {}, t = {} s)", r.name, num(threshold),
                            num(onset.time, 3)), {}, {}, Style::points, colour};
    for (const auto& [x, y] : onset.edge) band.x.push_back(x), band.y.push_back(y);
    if (!band.x.empty()) dep.series.push_back(band);
    Figure fo{r.id, fmt::format("failure plane angle from the horizontal at the onset (ε̄_p ≥ {})", num(threshold)),
              "deg", onset.angle};
    attach(fo, r.case_name);
    if (!fo.ref) fo = Figure{r.id, fo.figure, "deg", onset.angle, beta, beta - 5, beta + 5, "Rankine 45° + φ/2, ±5°"};
    fig.push_back(fo);
    fig.push_back({r.id, fmt::format("time at which the band ε̄_p ≥ {} first crosses the column (the onset)", num(threshold)),
                   "s", onset.time});
    fig.push_back({r.id, fmt::format("rms distance of that band's back edge from its fitted line (Δx = {} mm)",
                                     num(1e3 * r.dx)), "m", onset.rms_distance});
  }

  void collapse_study(const std::string& group, std::vector<Run> runs) {
    auto varies = [&](auto get) {
      std::set<double> v;
      for (const auto& r : runs) v.insert(get(r));
      return v.size() > 1;
    };
    const bool by_theta = varies([](const Run& r) { return r.theta; });
    const bool by_dx = varies([](const Run& r) { return r.dx; });
    const bool by_height = varies([](const Run& r) { return r.height; });
    if (by_theta) std::sort(runs.begin(), runs.end(), [](const Run& a, const Run& b) { return a.theta < b.theta; });
    else if (by_dx) std::sort(runs.begin(), runs.end(), [](const Run& a, const Run& b) { return a.dx > b.dx; });
    else if (by_height) std::sort(runs.begin(), runs.end(), [](const Run& a, const Run& b) { return a.height < b.height; });

    // Front against time.
    Chart front{"Front position along the bed against time", "time [s]", "front position from the back wall [m]", {}, {}, {}, true};
    for (size_t k = 0; k < runs.size(); ++k)
      if (!runs[k].diag.empty())
        front.series.push_back({runs[k].name, runs[k].diag.column("time"), runs[k].diag.column("front_position"),
                                Style::line, static_cast<int>(k)});
    // The final front of each case's reference, if it has one (dashed, in its first run's colour).
    std::set<std::string> drawn;
    for (size_t k = 0; k < runs.size(); ++k) {
      const Run& r = runs[k];
      Figure ref{"", "front position", "m", NAN};
      attach(ref, r.case_name);
      if (!ref.ref || r.diag.empty() || !drawn.insert(r.case_name).second) continue;
      const double t_end = r.diag.column("time").back();
      front.series.push_back({fmt::format("{}: reference final front ({})", r.case_name,
                                          ref.source.substr(0, ref.source.find(':'))),
                              {0.0, t_end}, {*ref.ref, *ref.ref}, Style::dashed, static_cast<int>(k)});
    }
    front.legend_left = true;
    if (!front.series.empty())
      chart(front, group + "_front.png",
            "The bulk front (diagnostics.csv: particles beyond a gap wider than the kernel support have left it); "
            "dashed: the final front of a case's reference, where there is one.");

    std::vector<Figure> fig;
    stress_free_study(group, runs, fig);

    // Deposit profiles with the references for these cases.
    Chart dep{"Final deposit profile", "distance along the bed from the back wall [m]", "deposit height normal to the bed [m]", {}, {}, {}, true};
    std::set<std::string> cases;
    for (size_t k = 0; k < runs.size(); ++k) {
      cases.insert(runs[k].case_name);
      if (!runs[k].deposit.empty())
        dep.series.push_back({runs[k].name, runs[k].deposit.column("x"), runs[k].deposit.column("height"), Style::line,
                              static_cast<int>(k)});
    }
    std::vector<const Reference*> prefs;
    for (const auto& r : refs)
      if (r.profile && cases.count(r.case_name)) {
        prefs.push_back(&r);
        dep.series.push_back({r.label, r.table.column("x"), r.table.column("height"), Style::dashed,
                              7 - static_cast<int>(prefs.size() - 1)});
      }

    const bool bui = cases.size() == 1 && cases.count("column_collapse_bui2008") > 0;  // the Bui study alone
    // Failure line (Bui): the right edge of the unmoved region, in the initial configuration.
    if (bui) {
      for (size_t k = 0; k < runs.size(); ++k) {
        const Run& r = runs[k];
        const auto frames = list_frames(r);
        if (frames.empty()) continue;
        const Frame f = read_frame_full(frames.back().file, r.theta);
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
                                {x_toe, x_toe - r.height / std::tan(beta * deg)}, {0.0, r.height}, Style::dashed, 8});
        Figure fa{r.id, "failure line angle from the horizontal: final dead zone (moved < 5 % H)", "deg", angle};
        attach(fa, r.case_name);
        if (!fa.ref) fa = Figure{r.id, fa.figure, "deg", angle, beta, beta - 5, beta + 5, "Rankine 45° + φ/2, ±5°"};
        fig.push_back(fa);
        fig.push_back({r.id, "failure line angle: final dead zone (moved < 20 % H)", "deg", angle20});
        onset_failure(r, static_cast<int>(runs.size() + k), dep, fig);  // markers in a colour of their own
      }
      dep.series.push_back({"initial column", {0, runs[0].width, runs[0].width}, {runs[0].height, runs[0].height, 0},
                            Style::dashed, 8});
    }
    if (!dep.series.empty())
      chart(dep, group + "_deposit.png",
            bui ? "Final surface (deposit_profile.csv) against the reference profiles (dashed); markers, in the "
                  "initial positions: the right edge of the region that moved less than 5 % of H by the final VTU "
                  "(the final dead zone) and the back edge of the band ε̄_p ≥ 0.05 (without the skin within 2h of the "
                  "front face) in the first frame in which it crosses the column from the bed to the top (the "
                  "failure plane at the onset), against the Rankine wedge."
                : "deposit_profile.csv of each run; references dashed where any exist for this case.");

    // Per-run figures.
    for (const auto& r : runs) {
      Figure ro{r.id, "runout (front − initial front)", "m", last(r.diag, "runout")};
      attach(ro, r.case_name);
      fig.push_back(ro);
      Figure fr{r.id, "front position", "m", last(r.diag, "front_position")};
      attach(fr, r.case_name);
      if (fr.ref) fig.push_back(fr);
      if (by_height)
        fig.push_back({r.id, fmt::format("runout / L₀ (a = H/L₀ = {})", num(r.height / r.width, 3)), "-",
                       last(r.diag, "runout") / r.width});
      Figure mh{r.id, "max height at the end", "m", last(r.diag, "max_height")};
      attach(mh, r.case_name);
      fig.push_back(mh);
      if (!r.deposit.empty()) {
        Figure ch{r.id, "deposit height at the back wall", "m", r.deposit.rows.front()[1]};
        attach(ch, r.case_name);
        if (ch.ref || bui) fig.push_back(ch);
      }
      for (const Reference* p : prefs) {
        if (p->case_name != r.case_name) continue;
        const auto xs = p->table.column("x"), hs = p->table.column("height");
        double s2 = 0;
        for (size_t i = 0; i < xs.size(); ++i) s2 += std::pow(profile_at(r.deposit, xs[i]) - hs[i], 2);
        fig.push_back({r.id, "rms height difference to " + p->label, "m", std::sqrt(s2 / xs.size()), std::nullopt,
                       std::nullopt, std::nullopt, p->file.filename().string()});
      }
    }
    // Stress noise: final frame and mid-flow (t ≈ 0.3 s).
    {
      std::vector<Figure> noise;
      for (const auto& r : runs) {
        const auto frames = list_frames(r);
        if (frames.empty()) continue;
        const FrameRef* mid = nearest_frame(frames, 0.3);
        noise.push_back({r.id, fmt::format("pressure noise at t = {} s", num(mid->time, 3)), "-",
                         pressure_noise(read_frame_full(mid->file, r.theta), r.dx)});
        noise.push_back({r.id, fmt::format("pressure noise at t = {} s (end)", num(frames.back().time, 3)), "-",
                         pressure_noise(read_frame_full(frames.back().file, r.theta), r.dx)});
      }
      fig.insert(fig.end(), noise.begin(), noise.end());
    }

    if (by_theta) {
      Chart rt{"Runout against bed inclination", "bed inclination θ [deg]", "runout along the bed [m]", {}, {}, {}, true};
      Series s{"gransph (" + fmt::format("Δx = {} mm", num(1e3 * runs[0].dx)) + ")", {}, {}, Style::line, 0};
      for (const auto& r : runs) s.x.push_back(r.theta), s.y.push_back(last(r.diag, "runout"));
      Series m = s;
      m.style = Style::points;
      m.label = "runs";
      rt.series = {s, m};
      rt.legend_left = true;
      chart(rt, group + "_runout_inclination.png",
            fmt::format("Runout at the end of each run (t = {} s). No tabulated laboratory runouts for these "
                        "inclinations were found to overlay (see the text).",
                        num(runs[0].simulated, 3)));
      // Velocity profile through the flowing layer.
      const double xs = 1.25 * runs[0].width, ts = 0.3;
      Chart vp{fmt::format("Velocity profile at x = {} m along the bed, t ≈ {} s", num(xs, 3), num(ts, 2)),
               "velocity along the bed u_x [m/s]", "height above the bed [m]", {}, {}, {}, true};
      for (size_t k = 0; k < runs.size(); ++k) {
        const Run& r = runs[k];
        const auto frames = list_frames(r);
        const FrameRef* fr = nearest_frame(frames, ts);
        if (!fr) continue;
        const Frame f = read_frame_full(fr->file, r.theta);
        std::vector<std::pair<double, double>> pts;
        for (size_t i = 0; i < f.x.size(); ++i)
          if (std::abs(f.x[i][0] - xs) < r.dx) pts.push_back({f.x[i][1], f.u[i][0]});
        std::sort(pts.begin(), pts.end());
        Series s2{r.name, {}, {}, Style::points, static_cast<int>(k)};
        for (auto [y, u] : pts) s2.x.push_back(u), s2.y.push_back(y);
        if (!s2.x.empty()) vp.series.push_back(s2);
      }
      vp.legend_left = true;
      if (!vp.series.empty())
        chart(vp, group + "_velocity_profile.png",
              "Particles within ±Δx of the station, from the VTU frame nearest the time; bed frame (x down the "
              "slope, y normal to the bed).");
    }
    // Front against η_max for the dp runs of a study that varies it (the diffusion studies).
    {
      // η_min held: the runs at the most common η_min (equal within 1 %: a default computed from
      // η_max and the same value typed in)
      auto same = [](double a, double b) { return std::abs(a - b) <= 0.01 * std::max(std::abs(a), std::abs(b)); };
      double eta_min = 0;
      int most = 0;
      for (const auto& r : runs) {
        if (r.diffusion != "dp") continue;
        const int c = static_cast<int>(std::count_if(runs.begin(), runs.end(), [&](const Run& o) {
          return o.diffusion == "dp" && same(o.eta_min, r.eta_min);
        }));
        if (c > most) most = c, eta_min = r.eta_min;
      }
      std::vector<const Run*> dp;
      std::set<double> etas;
      for (const auto& r : runs)
        if (r.diffusion == "dp" && r.eta_max > 0 && same(r.eta_min, eta_min)) dp.push_back(&r), etas.insert(r.eta_max);
      // (not where η_max follows θ, Δx or H through its default)
      if (etas.size() >= 3 && !by_theta && !by_dx && !by_height) {
        std::sort(dp.begin(), dp.end(), [](const Run* a, const Run* b) { return a->eta_max < b->eta_max; });
        Chart ce{"Front position against the upper clip η_max (diffusion dp)", "log₁₀ η_max [Pa s]",
                 "front position at the end [m]", {}, {}, {}, true};
        Series s{"gransph, dp", {}, {}, Style::line, 0};
        for (const Run* r : dp) s.x.push_back(std::log10(r->eta_max)), s.y.push_back(last(r->diag, "front_position"));
        Series m = s;
        m.style = Style::points, m.label = "runs";
        ce.series = {s, m};
        Figure ref{"", "front position", "m", NAN};
        attach(ref, dp.front()->case_name);
        if (ref.ref)
          ce.series.push_back({"experiment (" + ref.source.substr(0, ref.source.find(':')) + ")",
                               {s.x.front(), s.x.back()}, {*ref.ref, *ref.ref}, Style::dashed, 7});
        for (const auto& r : runs)
          if (r.diffusion == "none")
            ce.series.push_back({"no diffusive term", {s.x.front(), s.x.back()},
                                 {last(r.diag, "front_position"), last(r.diag, "front_position")}, Style::dashed, 3});
        ce.legend_left = true;
        chart(ce, group + "_front_eta_max.png",
              "Front position at the end of each dp run against η_max (η_min held), with the run without the "
              "diffusive term and the experimental value where one exists (dashed).");
      }
    }
    if (by_dx) {
      Chart rc{"Runout against particle spacing", "particle spacing Δx [mm]", "runout along the bed [m]", {}, {}, {}, true};
      Series s{"gransph", {}, {}, Style::line, 0};
      for (const auto& r : runs) s.x.push_back(1e3 * r.dx), s.y.push_back(last(r.diag, "runout"));
      Series m = s;
      m.style = Style::points, m.label = "runs";
      rc.series = {s, m};
      chart(rc, group + "_runout_dx.png", "Runout at the end of each run against the particle spacing.");
      // Observed order from three spacings halved in turn (runs sorted coarse → fine).
      for (size_t k = 0; k + 2 < runs.size(); ++k) {
        const Run &a = runs[k], &b = runs[k + 1], &c = runs[k + 2];
        if (std::abs(a.dx / b.dx - 2) > 0.01 || std::abs(b.dx / c.dx - 2) > 0.01) continue;
        const double ra = last(a.diag, "runout"), rb = last(b.diag, "runout"), rcv = last(c.diag, "runout");
        const double p = std::log2(std::abs((ra - rb) / (rb - rcv)));
        const double rinf = rcv + (rcv - rb) / (std::pow(2.0, p) - 1);
        // Profiles on a common grid (2 mm) to the furthest deposit.
        double xmax = 0;
        for (const Run* r : {&a, &b, &c}) xmax = std::max(xmax, r->deposit.column("x").back());
        double d1 = 0, d2 = 0;
        int n = 0;
        for (double x = 0.001; x < xmax; x += 0.002, ++n) {
          const double ha = profile_at(a.deposit, x), hb = profile_at(b.deposit, x), hc = profile_at(c.deposit, x);
          d1 += (ha - hb) * (ha - hb), d2 += (hb - hc) * (hb - hc);
        }
        const std::string set = fmt::format("Δx = {}, {}, {} mm", num(1e3 * a.dx), num(1e3 * b.dx), num(1e3 * c.dx));
        // Front histories on the coarse run's output times.
        auto front_change = [](const Run& u, const Run& v) {
          const auto tu = u.diag.column("time"), fu = u.diag.column("front_position");
          const auto tv = v.diag.column("time"), fv = v.diag.column("front_position");
          double s2 = 0;
          int m = 0;
          for (size_t i = 0; i < tu.size(); ++i)
            if (tu[i] <= tv.back()) s2 += std::pow(fu[i] - interp(tv, fv, tu[i]), 2), ++m;
          return m ? std::sqrt(s2 / m) : NAN;
        };
        const double f1 = front_change(a, b), f2 = front_change(b, c);
        fig.push_back({group, fmt::format("rms front-history change {}→{} mm", num(1e3 * a.dx), num(1e3 * b.dx)), "m", f1});
        fig.push_back({group, fmt::format("rms front-history change {}→{} mm", num(1e3 * b.dx), num(1e3 * c.dx)), "m", f2});
        fig.push_back({group, "observed order of the front history, " + set, "-", std::log2(f1 / f2)});
        fig.push_back({group, "observed order of the runout, " + set, "-", p});
        // Extrapolating is meaningful only for a converging sequence (p > 0, same-sign changes).
        if (p > 0.3 && (ra - rb) * (rb - rcv) > 0)
          fig.push_back({group, "Richardson-extrapolated runout, " + set, "m", rinf});
        else
          fig.push_back({group, "Richardson extrapolation, " + set + ": not converging, not extrapolated", "m", NAN});
        fig.push_back({group, fmt::format("rms profile change {}→{} mm", num(1e3 * a.dx), num(1e3 * b.dx)), "m", std::sqrt(d1 / n)});
        fig.push_back({group, fmt::format("rms profile change {}→{} mm", num(1e3 * b.dx), num(1e3 * c.dx)), "m", std::sqrt(d2 / n)});
        fig.push_back({group, "observed order of the deposit profile, " + set, "-", std::log2(std::sqrt(d1 / d2))});
      }
    }
    figures(fig);
  }

  void run_table(const std::vector<Run>& runs) {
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
};

}  // namespace

void add_report_options(CLI::App& cmd, ReportOptions& o) {
  cmd.add_option("OUT_DIR", o.run_dirs, "Runs' output folders (grouped into studies by their parent folder)")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd.add_option("--reference", o.reference_files, "A reference CSV (cases/reference/*.csv); repeatable")
      ->check(CLI::ExistingFile);
  cmd.add_option("--to", o.to_dir, "Folder for report.md and its PNGs (created)")->required();
}

int run_report(const ReportOptions& o) {
  if (o.run_dirs.empty()) throw std::runtime_error("no run folders given");
  if (o.to_dir.empty()) throw std::runtime_error("no report folder given (--to)");
  std::error_code ec;
  fs::create_directories(o.to_dir, ec);
  if (ec) throw std::runtime_error(fmt::format("{}: cannot make the folder ({})", o.to_dir, ec.message()));

  std::map<std::string, std::vector<Run>> groups;
  std::vector<Run> all;
  for (const auto& d : o.run_dirs) {
    Run r = read_run(d);
    groups[r.group].push_back(r);
    all.push_back(std::move(r));
  }
  Report rep(o);
  for (const auto& f : o.reference_files) rep.refs.push_back(read_reference(f));

  std::ostringstream& md = rep.md;
  const std::vector<std::string> order{"shear", "geostatic", "block", "bui2008", "resolution",
                                       "resolution_fixed_eta", "diffusion", "scatter", "rods", "rods_diffusion", "inclination",
                                       "aspect"};
  std::vector<std::string> names;
  for (const auto& o_ : order)
    if (groups.count(o_)) names.push_back(o_);
  for (const auto& [g, _] : groups)
    if (std::find(order.begin(), order.end(), g) == order.end()) names.push_back(g);
  for (const auto& group : names) {
    auto& runs = groups[group];
    std::sort(runs.begin(), runs.end(), [](const Run& a, const Run& b) { return a.name < b.name; });
    md << "## " << group << "\n\n";
    rep.run_table(runs);
    std::vector<Run> shear, blocks, geo, collapses;
    for (const auto& r : runs) {
      if (r.setup == "simple_shear") shear.push_back(r);
      else if (r.case_name.rfind("block_slope", 0) == 0) blocks.push_back(r);
      else if (r.front_wall) geo.push_back(r);
      else collapses.push_back(r);
    }
    if (!shear.empty()) rep.shear_study(group, shear);
    for (const auto& g : geo) rep.geostatic_study(group, g);
    if (!blocks.empty()) rep.block_study(group, blocks);
    if (!collapses.empty()) rep.collapse_study(group, collapses);
  }

  std::ostringstream head;
  head << "<!-- generated by gransph-report; edit the notes file, not this one -->\n\n";
  head << fmt::format("{} runs in {} studies; {} figures held to a band, {} of them outside it.\n\n", all.size(),
                      groups.size(), rep.n_held, rep.n_outside);
  if (!rep.refs.empty()) {
    head << "Reference files:\n\n";
    for (const auto& r : rep.refs)
      head << fmt::format("- `{}` ({}): {}\n", r.file.filename().string(), r.profile ? "profile, case " + r.case_name : "figures", r.source);
    head << "\n";
  }
  const fs::path out = fs::path(o.to_dir) / "measured.md";
  const fs::path tmp = fs::path(o.to_dir) / "measured.md.tmp";
  {
    std::ofstream f(tmp);
    f << head.str() << md.str();
    if (!f) throw std::runtime_error(fmt::format("{}: cannot write", tmp.string()));
  }
  fs::rename(tmp, out);
  // report.md: the notes (docs/validation/notes.md, if beside) followed by the measured part.
  const fs::path notes = fs::path(o.to_dir) / "notes.md";
  const fs::path report = fs::path(o.to_dir) / "report.md";
  {
    std::ofstream f(fs::path(o.to_dir) / "report.md.tmp");
    if (fs::exists(notes)) {
      std::ifstream n(notes);
      f << n.rdbuf() << "\n";
    } else {
      f << "# gransph verification and validation report\n\n";
    }
    f << "# Measured figures and plots\n\n" << head.str() << md.str();
    if (!f) throw std::runtime_error(fmt::format("{}: cannot write", report.string()));
  }
  fs::rename(fs::path(o.to_dir) / "report.md.tmp", report);
  rep.say(fmt::format("wrote {} ({} figures held to a band, {} outside)", report.string(), rep.n_held, rep.n_outside));
  return 0;
}

}  // namespace gransph::render
