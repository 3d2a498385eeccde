#include "case/case.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <limits>
#include <optional>
#include <sstream>
#include <utility>
#include <variant>

#include <fmt/format.h>

#include "case/terrain.hpp"
#include "core/error.hpp"
#include "material/material.hpp"
#include "reference/slip.hpp"

namespace gransph {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

using Points = std::vector<std::array<double, 2>>;
using Field = std::variant<double Case::*, int Case::*, bool Case::*, std::string Case::*, Points Case::*>;
struct Required {};
struct Computed {
  const char* rule;  // how the default follows from other keys (documentation)
};
using Default = std::variant<Required, Computed, double, int, bool, const char*>;

struct Spec {
  const char* section;
  const char* key;
  Field field;
  Default def;
  const char* unit;
  double min = -inf, max = inf;  // closed range unless the open flags say otherwise
  bool min_open = false, max_open = false;
  std::vector<std::string> choices = {};
  const char* doc = "";
};

const std::vector<Spec>& schema() {
  static const std::vector<Spec> s = {
      // [case]
      {"case", "name", &Case::name, Computed{"the case file's name without .toml"}, "", -inf, inf, false, false, {},
       "run name: output folder and file prefix (letters, digits, _ - .)"},
      {"case", "setup", &Case::setup, "collapse", "", -inf, inf, false, false, {"collapse", "simple_shear"},
       "collapse: a column released on a bed; simple_shear: a block under a prescribed homogeneous shear"},
      {"case", "dimension", &Case::dimension, 2, "", 2.0, 3.0, false, false, {},
       "2: plane strain (x along the bed, y normal to it); 3: z across the bed as well"},
      {"case", "end_time", &Case::end_time, 1.0, "s", 0.0, 1e4, true, false, {}, "simulated time at which the run stops"},
      {"case", "output_interval", &Case::output_interval, 0.02, "s", 0.0, inf, true, false, {},
       "simulated time between frames (and diagnostics rows)"},
      {"case", "stop_at_rest", &Case::stop_at_rest, true, "", -inf, inf, false, false, {},
       "stop before end_time once the material has come to rest"},
      {"case", "rest_speed", &Case::rest_speed, 0.005, "m/s", 0.0, inf, false, false, {},
       "at rest: the largest speed in the bulk (the particles the front counts) below this"},
      {"case", "rest_duration", &Case::rest_duration, 0.1, "s", 0.0, inf, false, false, {},
       "at rest: ... for at least this long (checked at every output)"},
      {"case", "checkpoint_interval", &Case::checkpoint_interval, 0.1, "s", 0.0, inf, false, false, {},
       "simulated time between checkpoints (for --restart; also written at the end and on SIGINT/SIGTERM; 0: only then)"},
      {"case", "slip_surfaces", &Case::slip_surfaces, true, "", -inf, inf, false, false, {},
       "extract the slip surfaces at the end of the run (as `gransph slip OUTDIR`: slip/*.vtp, *.csv, <name>_slip.pvd, "
       "the onset's failure plane in run.json); 2D runs only: set false in 3D"},
      {"case", "slip_threshold", &Case::slip_threshold, reference::default_slip_threshold, "", 0.0, inf, true, false, {},
       "accumulated plastic strain whose iso-line is the slip surface: 25 × the elastic strain at yield (~0.002), above "
       "the diffuse yielding before the band forms (0.02–0.05), the lower end of the band (0.05 to > 1) on the shipped "
       "columns (cases/README.md, Slip surfaces)"},
      // [material]
      {"material", "model", &Case::material_model, "drucker_prager", "", -inf, inf, false, false, Material::names(),
       "the constitutive model: drucker_prager (Ikari & Gotoh 2016, elastic–perfectly plastic; docs/method.md §1) or "
       "mu_i (elastic–viscoplastic μ(I), Jop et al. 2006 with the return of Dunatunga & Kamrin 2015; §6.3)"},
      {"material", "density", &Case::density, Required{}, "kg/m^3", 1.0, 1e5, false, false, {},
       "initial density ρ₀ (with the state pressure the reference: the column starts at ρ_c (1 + p₀/K))"},
      {"material", "youngs_modulus", &Case::youngs_modulus, Required{}, "Pa", 0.0, 1e12, true, false, {}, "Young's modulus E"},
      {"material", "poisson_ratio", &Case::poisson_ratio, Required{}, "", 0.0, 0.5, false, true, {}, "Poisson's ratio ν"},
      {"material", "friction_angle", &Case::friction_angle, Required{}, "deg", 0.0, 60.0, true, false, {},
       "internal friction angle φ (mu_i: the static φ_s, μ_s = tan φ_s)"},
      {"material", "dilatancy_angle", &Case::dilatancy_angle, 0.0, "deg", 0.0, 60.0, false, false, {},
       "dilatancy angle ψ (≤ φ; 0: no volume change in plastic flow)"},
      {"material", "cohesion", &Case::cohesion, 0.0, "Pa", 0.0, 1e9, false, false, {}, "cohesion c"},
      {"material", "pressure", &Case::pressure, Computed{"the model's: \"rate\" for drucker_prager, \"state\" for mu_i"}, "", -inf, inf,
       false, false, {"rate", "state"},
       "rate: the pressure of Hooke's rate form with the tension cut-off (I&G 3, Bui et al. 2008); state: "
       "p = K max(0, ρ/ρ_c − 1) from the carried density, σ = 0 below ρ_c (docs/method.md §6.1)"},
      {"material", "critical_density", &Case::critical_density, Computed{"material.density"}, "kg/m^3", 1.0, 1e5,
       false, false, {}, "ρ_c of the state pressure: the density below which the material is a grain gas (σ = 0)"},
      {"material", "dp_fit", &Case::dp_fit, "plane_strain", "", -inf, inf, false, false,
       {"plane_strain", "simple_shear"},
       "Drucker–Prager's cone from φ and c: plane_strain α_φ = tan φ/√(9 + 12 tan²φ), κ = 3c/√(9 + 12 tan²φ) (Bui et "
       "al. 2008; flows at τ/p = 3α_φ ≈ sin φ); simple_shear α_φ = tan φ/3, κ = c (flows at τ = c + p tan φ)"},
      // μ(I): the defaults are the glass beads of Jop, Forterre & Pouliquen (2005)
      {"material", "dynamic_friction_angle", &Case::dynamic_friction_angle, 32.76, "deg", 0.0, 80.0, true, true, {},
       "mu_i: φ₂, μ₂ = tan φ₂ the friction μ(I) tends to at large I (> friction_angle, whose tan is μ_s)"},
      {"material", "inertial_number_scale", &Case::inertial_number_scale, 0.279, "", 0.0, 100.0, true, false, {},
       "mu_i: I₀ in μ(I) = μ_s + (μ₂ − μ_s)/(I₀/I + 1)"},
      {"material", "grain_diameter", &Case::grain_diameter, 0.0005, "m", 0.0, 1.0, true, false, {},
       "mu_i: d in the inertial number I = γ̇ d/√(p/ρ_s)"},
      {"material", "grain_density", &Case::grain_density, 2450.0, "kg/m^3", 1.0, 1e5, false, false, {},
       "mu_i: ρ_s, the grains' own density (≥ critical_density)"},
      // [column]
      {"column", "width", &Case::width, Computed{"required, but 2 × column.radius for a cylinder (unused with a release)"}, "m", 0.0, 1e3, true, false, {},
       "column (or shear block) extent along the bed"},
      {"column", "height", &Case::height, Computed{"required, but the release's thickness with a [release]"}, "m", 0.0,
       1e3, true, false, {},
       "column (or shear block) extent normal to the bed"},
      {"column", "k0", &Case::k0, Computed{"1 - sin(friction_angle)"}, "", 0.0, 2.0, false, false, {},
       "initial lateral stress ratio K₀ = σ_h/σ_v (σ_zz too)"},
      {"column", "shape", &Case::shape, "box", "", -inf, inf, false, false, {"box", "cylinder"},
       "3D: a box [0, width] × [0, height] × across [0, depth], or a cylinder of column.radius and column.height "
       "standing in the middle of the bed (no walls: an axisymmetric collapse)"},
      {"column", "depth", &Case::depth, Computed{"required when case.dimension = 3 and shape = \"box\""}, "m", 0.0, 1e3,
       false, false, {}, "3D box: the column's extent across the bed (z)"},
      {"column", "radius", &Case::radius, Computed{"required when shape = \"cylinder\""}, "m", 0.0, 1e3, false, false,
       {}, "cylinder: the column's radius"},
      {"column", "position", &Case::position, 0.0, "m", 0.0, 1e4, false, false, {},
       "arc length along the bed of the column's upslope face (0: against the back wall)"},
      // [bed]
      {"bed", "inclination", &Case::inclination, 0.0, "deg", 0.0, 80.0, false, false, {},
       "bed angle θ from the horizontal; material runs down the slope"},
      {"bed", "profile", &Case::profile, Computed{"bed.profile_file, else none (a straight bed)"}, "m", -inf, inf, false,
       false, {}, "terrain (2D): the bed through these world points [[x, y], ...], x increasing, from the foot of the "
                  "back wall; sets bed.inclination (of its first segment) and bed.length (its arc length)"},
      {"bed", "profile_file", &Case::profile_file, "", "", -inf, inf, false, false, {},
       "bed.profile from a CSV file of x,y rows [m] (a header line allowed), relative to the case file"},
      {"bed", "length", &Case::length, Computed{"required when setup = collapse, unless bed.profile"}, "m", 0.0, 1e4, true,
       false, {}, "bed length from the back wall; a particle passing its end stops the run"},
      {"bed", "condition", &Case::condition, "no-slip", "", -inf, inf, false, false,
       {"no-slip", "free-slip", "friction"}, "bed and wall condition"},
      {"bed", "friction_angle", &Case::bed_friction_angle, Computed{"material.friction_angle"}, "deg", 0.0, 89.0,
       false, false, {}, "Coulomb bed friction angle δ (condition = friction)"},
      {"bed", "wall_height", &Case::wall_height, Computed{"1.2 * column.height"}, "m", 0.0, 1e4, true, false, {},
       "height of the back wall (and front wall)"},
      {"bed", "front_wall", &Case::front_wall, false, "", -inf, inf, false, false, {},
       "close the column's front with a wall too (a box: the column at rest)"},
      {"bed", "runout_length", &Case::runout_length, 0.0, "m", 0.0, 1e4, false, false, {},
       "a horizontal run-out zone this long after the straight bed (a flume: the slope at bed.inclination, then level); "
       "0: none"},
      {"bed", "back_wall", &Case::back_wall, true, "", -inf, inf, false, false, {},
       "a wall at the bed's start (s = 0); false: the bed just begins there"},
      {"bed", "width", &Case::bed_width, Computed{"column.depth (box), bed.length (cylinder)"}, "m", 0.0, 1e4, false,
       false, {}, "3D: the bed's extent across (z from 0); the box column lies in its middle"},
      {"bed", "side_walls", &Case::side_walls, Computed{"true for a box, false for a cylinder"}, "", -inf, inf, false,
       false, {}, "3D: walls along both edges of the bed (z = 0 and z = bed.width): a channel"},
      {"bed", "side_wall_condition", &Case::side_condition, "free-slip", "", -inf, inf, false, false,
       {"no-slip", "free-slip", "friction"}, "3D: the side walls' condition (friction: bed.friction_angle)"},
      {"bed", "channel_width", &Case::channel_width, 0.0, "m", 0.0, 1e4, false, false, {},
       "2D: the width W of a laboratory channel whose two side walls grip the flow (docs/method.md §6.4): a force "
       "tan δ_w · 2|σ_zz|/W per unit volume against each moving particle's velocity (0: no walls, plane strain)"},
      {"bed", "side_wall_friction_angle", &Case::side_wall_friction_angle, 0.0, "deg", 0.0, 89.0, false, false, {},
       "2D: δ_w, the Coulomb friction angle of the channel's side walls (with bed.channel_width)"},
      {"bed", "surface_file", &Case::surface_file, "", "", -inf, inf, false, false, {},
       "3D terrain: the bed is this DEM (GeoTIFF, ESRI ASCII grid, anything GDAL reads; north-up, elevations in metres "
       "in a projected CRS), relative to the case file; sets bed.inclination (its mean plane's) and bed.length and "
       "bed.width (its extent in that plane); needs a [release]; no walls"},
      {"bed", "surface_window", &Case::surface_window, Computed{"the whole raster"}, "m", -inf, inf, false, false, {},
       "a crop of bed.surface_file [[xmin, ymin], [xmax, ymax]] in the raster's map coordinates (its CRS)"},
      {"bed", "surface_resample", &Case::surface_resample, Computed{"numerics.particle_spacing"}, "m", 0.0, 1e4, true,
       false, {}, "the spacing the DEM is resampled at, in the frame of its mean plane: the surface the dummy layers "
                  "follow (bilinear between these nodes); coarser smooths the ground"},
      // [release]
      {"release", "polygon", &Case::release_polygon, Computed{"release.polygon_file, else none"}, "m", -inf, inf, false,
       false, {}, "the release area on bed.surface_file: [[x, y], ...] in its map coordinates (at least 3 points); "
                  "the material inside it, from the ground up, is released, the rest is bed"},
      {"release", "polygon_file", &Case::release_polygon_file, "", "", -inf, inf, false, false, {},
       "release.polygon from a CSV file of x,y rows (map coordinates; a header line allowed), relative to the case file"},
      {"release", "depth", &Case::release_depth, 0.0, "m", 0.0, 1e3, false, false, {},
       "the release's depth, normal to the slope (required unless release.surface_file)"},
      {"release", "surface_file", &Case::release_surface_file, "", "", -inf, inf, false, false, {},
       "the sliding surface, a raster on bed.surface_file's grid: the release is the ground between it and "
       "bed.surface_file inside release.polygon (the depth the difference of the two); the bed is the lower of the two"},
      // [numerics]
      {"numerics", "particle_spacing", &Case::particle_spacing, Required{}, "m", 0.0, inf, true, false, {},
       "initial particle spacing Δx"},
      {"numerics", "smoothing_ratio", &Case::smoothing_ratio, 1.2, "", 1.0, 2.0, false, false, {}, "h / Δx"},
      {"numerics", "kernel", &Case::kernel, "cubic_spline", "", -inf, inf, false, false,
       {"cubic_spline", "wendland_c2"}, "smoothing kernel (support 2h)"},
      {"numerics", "velocity_gradient", &Case::velocity_gradient, "corrected", "", -inf, inf, false, false,
       {"corrected", "standard"},
       "standard: Σ V_b (u_b − u_a) ⊗ ∇W (Bui et al. 2008); corrected: times A⁻¹, A = Σ V_b x_ba ⊗ ∇W, "
       "exact for linear fields (falls back to standard where det A < 0.25, near-isolated particles)"},
      {"numerics", "density", &Case::density_update,
       Computed{"\"summation\" with material.pressure = \"rate\", \"continuity\" with \"state\""}, "", -inf, inf,
       false, false, {"summation", "continuity"},
       "continuity: Dρ/Dt = Σ m_b u_ab·∇W (I&G 1); summation: Σ m_b W_ab with the free-surface form "
       "ρ_Σ + max(0, ρ_prev − ρ_Σ) ρ₀/ρ_prev (no drift of density against particle spacing)"},
      {"numerics", "diffusion", &Case::diffusion, Computed{"the model's: \"dp\" for drucker_prager, \"artificial_viscosity\" for mu_i"}, "", -inf, inf,
       false, false,
       {"dp", "mc", "eta0", "none", "artificial_viscosity"},
       "stabilisation: dp (Drucker–Prager η, I&G), mc (Mohr–Coulomb η), eta0 (μ_eΔt), none, or Monaghan artificial viscosity"},
      {"numerics", "eta_max", &Case::eta_max, Computed{"(κ + α_φ ρ g cosθ H) / (4 √(g/H)): η_DP at the column base (θ: the bed under it) at |ε̇| = 2√(g/H); simple shear: τ_y/γ̇"}, "Pa s",
       0.0, inf, false, false, {}, "upper clip of η (dp, mc)"},
      {"numerics", "eta_min", &Case::eta_min, Computed{"1e-3 * eta_max"}, "Pa s", 0.0, inf, false, false, {},
       "lower clip of η (dp, mc)"},
      {"numerics", "cfl", &Case::cfl, 0.6, "", 0.0, 1.0, true, false, {},
       "C_cfl in Δt ≤ C_cfl h/(c_p + |u|max) (stable to 1.4: cases/README.md, Time step)"},
      {"numerics", "cfl_viscous", &Case::cfl_viscous, 0.125, "", 0.0, 1.0, true, false, {},
       "C_visc in Δt ≤ C_visc ρ h²/η_max"},
      {"numerics", "cfl_force", &Case::cfl_force, 0.25, "", 0.0, 1.0, true, false, {}, "C_f in Δt ≤ C_f √(h/|a|max)"},
      {"numerics", "substep_increment", &Case::substep_increment, 2.0, "", 0.0, 100.0, true, false, {},
       "Λ_max: where a step yields, the stress is integrated in sub-steps whose elastic increment 2GΔt|ė| is at most "
       "Λ_max times the yield cone's radius (cases/README.md, Stress sub-steps)"},
      {"numerics", "max_substeps", &Case::max_substeps, 32, "", 1.0, 1000.0, false, false, {},
       "at most this many stress sub-steps per step; 1: one explicit stress update per step (Bui et al. 2008)"},
      {"numerics", "gravity", &Case::gravity, 9.81, "m/s^2", 0.0, 100.0, false, false, {},
       "gravitational acceleration (vertical in the world frame)"},
      {"numerics", "av_alpha", &Case::av_alpha, Computed{"the model's: 0.1 for drucker_prager, 0.02 for mu_i"}, "", 0.0,
       10.0, false, false, {}, "Monaghan α (diffusion = artificial_viscosity)"},
      {"numerics", "av_pairs", &Case::av_pairs, Computed{"the model's: approaching for drucker_prager, all for mu_i"}, "",
       -inf, inf, false, false, {"approaching", "all"},
       "the pairs the artificial viscosity acts on: approaching (Monaghan 1992: it resists compression only) or all (a "
       "bulk viscosity that resists separation as well, so that a material without tension is not dilated by it)"},
      {"numerics", "av_beta", &Case::av_beta, 0.0, "", 0.0, 10.0, false, false, {},
       "Monaghan β (diffusion = artificial_viscosity)"},
      {"numerics", "contact_threshold", &Case::contact_threshold,
       Computed{"0.02 with material.pressure = \"rate\", 0 with \"state\" (its own pressure keeps particles apart)"},
       "", 0.0, 1.0, false, false, {},
       "a compressive contact pressure K (ρ/ρ₀ − 1 − threshold) acts where the (summation) density exceeds "
       "ρ₀ by more than this, so stress-free particles cannot clump (0: off; not in I&G, a regularisation)"},
      {"numerics", "stress_diffusion", &Case::stress_diffusion, 0.0, "", 0.0, 10.0, false, false, {},
       "ζ of the stress diffusion Dσ/Dt += ζ h c_p ∇²(σ − σ_hydrostatic) (Feng et al. 2021; 0: off; ζ × cfl ≤ 0.1)"},
      {"numerics", "density_diffusion", &Case::density_diffusion,
       Computed{"0.1 with material.pressure = \"state\", else 0"}, "", 0.0, 1.0, false, false, {},
       "δ of the density diffusion Dρ/Dt += δ h c_p ∇²(ρ − ρ_hydrostatic) (δ-SPH, Molteni & Colagrossi 2009) with the "
       "continuity density: it keeps the carried density's particle noise below the state pressure's p/K (0: off)"},
      {"numerics", "reorder_interval", &Case::reorder_interval, 100, "steps", 0.0, 1e9, false, false, {},
       "re-sort material particles by cell every this many steps (0: never)"},
      // [shear]
      {"shear", "rate", &Case::shear_rate, 1.0, "1/s", 0.0, 1e6, true, false, {}, "shear rate γ̇ (setup = simple_shear)"},
      {"shear", "pressure", &Case::shear_pressure, 1e4, "Pa", 0.0, 1e12, false, false, {},
       "initial vertical confining stress p₀ = −σ_yy (setup = simple_shear)"},
      {"shear", "k0", &Case::shear_k0, 1.0, "", 0.0, 2.0, false, false, {},
       "initial σ_xx/σ_yy = σ_zz/σ_yy (1: isotropic confinement)"},
  };
  return s;
}

std::string type_name(const Field& f) {
  switch (f.index()) {
    case 0: return "number";
    case 1: return "integer";
    case 2: return "boolean";
    case 3: return "string";
    default: return "array of [x, y] points";
  }
}

std::string node_type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    default: return "a date/time";
  }
}

std::string fmt_number(double v) {
  if (v == inf) return "inf";
  if (v == -inf) return "-inf";
  return fmt::format("{:g}", v);
}

std::string allowed_text(const Spec& s) {
  if (!s.choices.empty()) {
    std::string out;
    for (const auto& c : s.choices) out += (out.empty() ? "" : ", ") + ("\"" + c + "\"");
    return "one of " + out;
  }
  if (s.field.index() == 2) return "true or false";
  if (s.field.index() == 3) return "a string";
  if (s.field.index() == 4) {
    if (std::string(s.key) == "surface_window") return "[[xmin, ymin], [xmax, ymax]] [m]";
    if (std::string(s.section) == "release") return "[[x, y], ...]: at least 3 points [m]";
    return "[[x, y], ...]: at least 2 points, x increasing [m]";
  }
  if (s.min == -inf && s.max == inf) return "any " + type_name(s.field);
  std::string lo = s.min == -inf ? "" : fmt_number(s.min) + (s.min_open ? " < " : " <= ");
  std::string hi = s.max == inf ? "" : (s.max_open ? " < " : " <= ") + fmt_number(s.max);
  return lo + "value" + hi + (s.unit[0] ? std::string(" [") + s.unit + "]" : "");
}

std::string default_text(const Default& d) {
  return std::visit(
      [](auto&& v) -> std::string {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, Required>) return "required";
        else if constexpr (std::is_same_v<T, Computed>) return std::string("computed: ") + v.rule;
        else if constexpr (std::is_same_v<T, double>) return fmt_number(v);
        else if constexpr (std::is_same_v<T, int>) return std::to_string(v);
        else if constexpr (std::is_same_v<T, bool>) return v ? "true" : "false";
        else return std::string("\"") + v + "\"";
      },
      d);
}

// A key or value as it may be echoed in a message: control bytes escaped, at most 60 characters.
std::string printable(const std::string& text) {
  std::string out;
  for (unsigned char ch : text) {
    if (out.size() >= 60) return out + "…";
    if (ch < 0x20 || ch == 0x7f) out += fmt::format("\\x{:02x}", ch);
    else out += static_cast<char>(ch);
  }
  return out;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string suggestion(const std::string& word, const std::vector<std::string>& known) {
  std::string best;
  std::size_t best_d = 3;
  for (const auto& k : known) {
    const std::size_t d = edit_distance(word, k);
    if (d < best_d) best_d = d, best = k;
  }
  return best.empty() ? "" : " (did you mean '" + best + "'?)";
}

std::vector<std::string> sections() {
  std::vector<std::string> out;
  for (const auto& s : schema())
    if (std::find(out.begin(), out.end(), s.section) == out.end()) out.push_back(s.section);
  return out;
}

std::vector<std::string> keys_of(const std::string& section) {
  std::vector<std::string> out;
  for (const auto& s : schema())
    if (section == s.section) out.push_back(s.key);
  return out;
}

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& x : v) out += (out.empty() ? "" : ", ") + x;
  return out;
}

// Parses a --set value as a TOML value; a bare word that is not TOML is taken as a string.
toml::table override_value(const std::string& value) {
  try {
    return toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    toml::table t;
    t.insert("v", value);
    return t;
  }
}

class Loader {
 public:
  Loader(std::string source, const Overrides& overrides) : source_(std::move(source)) {
    for (const auto& [k, v] : overrides) origin_[k] = "--set " + k + "=" + v;
  }

  [[noreturn]] void fail(const std::string& section, const std::string& key, const std::string& what) const {
    const std::string full = key.empty() ? section : section + "." + key;
    auto it = origin_.find(full);
    std::string where = source_ + (it != origin_.end() ? " (" + it->second + ")" : "");
    throw CaseError(where, key.empty() ? "[" + printable(section) + "]" : "[" + printable(section) + "] " + printable(key),
                    what);
  }

  Case load(toml::table raw, const Overrides& overrides) {
    for (const auto& [key, value] : overrides) {
      const auto dot = key.find('.');
      const std::string sec = key.substr(0, dot), k = key.substr(dot + 1);
      toml::table parsed = override_value(value);
      if (!raw.contains(sec)) raw.insert(sec, toml::table{});
      if (auto* t = raw[sec].as_table()) t->insert_or_assign(k, *parsed.get("v"));
      else fail(sec, "", "is not a table");
    }
    check_unknown(raw);
    Case c{};
    c.file = source_;
    std::vector<const Spec*> computed;
    for (const auto& spec : schema()) {
      const toml::node* node = raw[spec.section][spec.key].node();
      if (node) {
        assign(c, spec, *node);
      } else if (std::holds_alternative<Required>(spec.def)) {
        fail(spec.section, spec.key, "missing; required, " + allowed_text(spec) + (spec.doc[0] ? " — " + std::string(spec.doc) : ""));
      } else if (std::holds_alternative<Computed>(spec.def)) {
        computed.push_back(&spec);
      } else {
        assign_default(c, spec);
      }
    }
    resolve_profile(c, raw);  // before the computed defaults: bed.length and eta_max follow from it
    resolve_terrain(c, raw, std::filesystem::path(source_).parent_path(),
                    [this](const std::string& sec, const std::string& key, const std::string& what) { fail(sec, key, what); });
    for (const Spec* spec : computed) compute_default(c, *spec);
    parse_choices(c);
    check_consistency(c);
    fill_resolved(c);
    return c;
  }

 private:
  // [[x, y], ...] as points (finite numbers).
  Points points(const Spec& s, const toml::node& n, const std::string& want) const {
    const toml::array* a = n.as_array();
    if (!a) fail(s.section, s.key, want);
    Points out;
    for (std::size_t k = 0; k < a->size(); ++k) {
      const toml::array* q = (*a)[k].as_array();
      std::optional<double> x, y;
      auto num = [](const toml::node& v) -> std::optional<double> {
        if (v.is_floating_point()) return v.as_floating_point()->get();
        if (v.is_integer()) return static_cast<double>(v.as_integer()->get());
        return std::nullopt;
      };
      if (q && q->size() == 2) x = num((*q)[0]), y = num((*q)[1]);
      if (!x || !y || !std::isfinite(*x) || !std::isfinite(*y))
        fail(s.section, s.key, fmt::format("point {} is not a pair of finite numbers [x, y]; allowed: {}", k + 1,
                                           allowed_text(s)));
      out.push_back({*x, *y});
    }
    return out;
  }

  // bed.profile_file, relative to the case file's folder (case/terrain.hpp reads it).
  Points read_profile(const std::string& file) const {
    namespace fs = std::filesystem;
    const fs::path path = fs::path(file).is_absolute() ? fs::path(file) : fs::path(source_).parent_path() / file;
    return read_points(path, [this](const std::string& s, const std::string& k, const std::string& what) { fail(s, k, what); },
                       "bed", "profile_file");
  }

  // The bed's inclination under the middle of the column [deg]: bed.inclination, or on a profile
  // that of the segment the column stands on.
  static double inclination_under_column(const Case& c) {
    const double mid = c.position + 0.5 * c.width;
    double s = 0.0;
    for (std::size_t k = 1; k < c.profile.size(); ++k) {
      const double dx = c.profile[k][0] - c.profile[k - 1][0], dy = c.profile[k][1] - c.profile[k - 1][1];
      s += std::hypot(dx, dy);
      if (mid <= s || k + 1 == c.profile.size()) return std::atan2(-dy, dx) * 180.0 / M_PI;
    }
    return c.inclination;
  }

  // A terrain profile sets the bed's inclination (of its first segment) and length (its arc
  // length); both keys are the profile's then, and may not be given too.
  void resolve_profile(Case& c, const toml::table& raw) const {
    const bool inline_profile = raw["bed"]["profile"].node() != nullptr;
    if (inline_profile && !c.profile_file.empty())
      fail("bed", "profile_file", "given with bed.profile; allowed: one of the two");
    if (!c.profile_file.empty()) c.profile = read_profile(c.profile_file);
    if (c.profile.empty()) return;
    const char* key = inline_profile ? "profile" : "profile_file";
    if (c.runout_length > 0.0) fail("bed", "runout_length", std::string("is for a straight bed; allowed: 0 with bed.") + key);
    if (c.dimension != 2) fail("bed", key, "is for 2D only (3D terrain is not built yet); allowed: case.dimension = 2");
    if (c.profile.size() < 2)
      fail("bed", key, fmt::format("has {} point{}; allowed: at least 2", c.profile.size(), c.profile.size() == 1 ? "" : "s"));
    double length = 0.0;
    for (std::size_t k = 1; k < c.profile.size(); ++k) {
      const double dx = c.profile[k][0] - c.profile[k - 1][0], dy = c.profile[k][1] - c.profile[k - 1][1];
      if (!(dx > 0.0))
        fail("bed", key, fmt::format("point {} (x = {} m) does not lie beyond point {} (x = {} m); allowed: x increasing",
                                     k + 1, c.profile[k][0], k, c.profile[k - 1][0]));
      length += std::hypot(dx, dy);
    }
    const double dx0 = c.profile[1][0] - c.profile[0][0], dy0 = c.profile[1][1] - c.profile[0][1];
    const double inclination = std::atan2(-dy0, dx0) * 180.0 / M_PI;
    // Given too (a resolved case read back), they must be the profile's.
    const std::pair<const char*, double> implied[] = {{"inclination", inclination}, {"length", length}};
    for (const auto& [k, v] : implied)
      if (const toml::node* n = raw["bed"][k].node(); n && !(std::abs(n->value_or(0.0) - v) <= 1e-9 * std::max(1.0, v)))
        fail("bed", k, fmt::format("is set by bed.{} ({:.10g}); allowed: leave it out with a profile", key, v));
    c.inclination = inclination;
    c.length = length;
    if (c.inclination < 0.0 || c.inclination > 80.0)
      fail("bed", key, fmt::format("its first segment rises at {:.3g} deg; allowed: a first segment level or falling "
                                   "(0 to 80 deg down towards +x)", -c.inclination));
  }

  void check_unknown(const toml::table& raw) const {
    const auto known_sections = sections();
    for (const auto& [sec_key, sec_node] : raw) {
      const std::string sec(sec_key.str());
      if (std::find(known_sections.begin(), known_sections.end(), sec) == known_sections.end())
        fail(sec, "", "unknown section" + suggestion(sec, known_sections) + "; sections: " + join(known_sections));
      const toml::table* t = sec_node.as_table();
      if (!t) fail(sec, "", "must be a table ([" + sec + "]), got " + node_type_name(sec_node));
      const auto known = keys_of(sec);
      for (const auto& [k, v] : *t) {
        const std::string key(k.str());
        if (std::find(known.begin(), known.end(), key) == known.end())
          fail(sec, key, "unknown key" + suggestion(key, known) + "; keys of [" + sec + "]: " + join(known));
      }
    }
  }

  void check_range(const Spec& s, double v) const {
    const bool low = s.min_open ? v <= s.min : v < s.min;
    const bool high = s.max_open ? v >= s.max : v > s.max;
    if (!std::isfinite(v) || low || high)
      fail(s.section, s.key, fmt::format("{} is out of range; allowed: {}", fmt_number(v), allowed_text(s)));
  }

  void assign(Case& c, const Spec& s, const toml::node& n) const {
    const std::string want = "expected " + type_name(s.field) + (s.unit[0] ? std::string(" [") + s.unit + "]" : "") +
                             ", got " + node_type_name(n) + "; allowed: " + allowed_text(s);
    std::visit(
        [&](auto member) {
          using T = std::remove_reference_t<decltype(c.*member)>;
          if constexpr (std::is_same_v<T, double>) {
            std::optional<double> v;
            if (n.is_floating_point()) v = n.as_floating_point()->get();
            else if (n.is_integer()) v = static_cast<double>(n.as_integer()->get());
            if (!v) fail(s.section, s.key, want);
            check_range(s, *v);
            c.*member = *v;
          } else if constexpr (std::is_same_v<T, int>) {
            if (!n.is_integer()) fail(s.section, s.key, want);
            const auto v = n.as_integer()->get();
            check_range(s, static_cast<double>(v));
            c.*member = static_cast<int>(v);
          } else if constexpr (std::is_same_v<T, bool>) {
            if (!n.is_boolean()) fail(s.section, s.key, want);
            c.*member = n.as_boolean()->get();
          } else if constexpr (std::is_same_v<T, Points>) {
            c.*member = points(s, n, want);
          } else {
            if (!n.is_string()) fail(s.section, s.key, want);
            const std::string v = n.as_string()->get();
            if (!s.choices.empty() && std::find(s.choices.begin(), s.choices.end(), v) == s.choices.end())
              fail(s.section, s.key, "\"" + printable(v) + "\" is not allowed" + suggestion(v, s.choices) + "; allowed: " + allowed_text(s));
            c.*member = v;
          }
        },
        s.field);
  }

  void assign_default(Case& c, const Spec& s) const {
    std::visit(
        [&](auto member) {
          using T = std::remove_reference_t<decltype(c.*member)>;
          if constexpr (std::is_same_v<T, double>) c.*member = std::get<double>(s.def);
          else if constexpr (std::is_same_v<T, int>) c.*member = std::get<int>(s.def);
          else if constexpr (std::is_same_v<T, bool>) c.*member = std::get<bool>(s.def);
          else if constexpr (std::is_same_v<T, Points>) c.*member = {};
          else c.*member = std::get<const char*>(s.def);
        },
        s.field);
  }

  void compute_default(Case& c, const Spec& s) const {
    const std::string key = std::string(s.section) + "." + s.key;
    if (key == "case.name") {
      c.name = std::filesystem::path(source_).stem().string();
      if (c.name.empty()) c.name = "case";
    } else if (key == "column.width") {
      if (c.has_release()) {
        c.width = c.release_thickness;  // not used: the release is the material
        return;
      }
      if (c.shape != "cylinder") fail(s.section, s.key, "missing; required, " + allowed_text(s) + " — " + s.doc);
      c.width = 2.0 * c.radius;  // radius is given (else its own default fails below)
    } else if (key == "column.height") {
      if (!c.has_release()) fail(s.section, s.key, "missing; required, " + allowed_text(s) + " — " + s.doc);
      c.height = c.release_thickness;  // for the defaults that follow from it (eta_max, the wall height)
    } else if (key == "column.k0") {
      c.k0 = 1.0 - std::sin(c.friction_angle * M_PI / 180.0);
    } else if (key == "bed.profile") {
      // read from bed.profile_file, if any, by resolve_profile
    } else if (key == "bed.length") {
      if (!c.profile.empty() || c.surface) return;  // its arc length (resolve_profile), a DEM's extent (resolve_terrain)
      if (c.setup == "collapse") fail(s.section, s.key, "missing; required when setup = \"collapse\", " + allowed_text(s));
      c.length = c.width;
    } else if (key == "bed.friction_angle") {
      c.bed_friction_angle = c.friction_angle;
    } else if (key == "bed.wall_height") {
      c.wall_height = 1.2 * c.height;
    } else if (key == "numerics.eta_max") {
      // The Drucker–Prager coefficient (I&G 15) at the column's base, p = ρ g_n H, strained at
      // |ε̇| = 2√(g/H) — the collapse's own time scale √(H/g); independent of Δx so that a
      // resolution study refines the discretisation, not the physics. (Simple shear: τ_y/γ̇.)
      // The yield stress of the model (I&G 15: κ + α_φ p_I, p_I = −I₁), at I₁ = −3p₀ (simple shear) or
      // at I₁ = −p_base, the vertical stress alone (a diagonal σ, so that its trace is p_base exactly).
      const Material m = Material::from_case(c);
      if (c.setup == "simple_shear") {
        c.eta_max = m.yield_stress(-c.shear_pressure * Tensor3::Identity()) / c.shear_rate;
      } else {
        const double g = std::max(c.gravity, 1e-3);
        const double p_base = c.density * g * std::cos(inclination_under_column(c) * M_PI / 180.0) * c.height;
        const Tensor3 base = Eigen::Vector3d(-p_base, 0.0, 0.0).asDiagonal();
        c.eta_max = m.yield_stress(base) / (2.0 * 2.0 * std::sqrt(g / c.height));
      }
    } else if (key == "column.depth") {
      if (c.dimension == 3 && c.shape == "box" && !c.surface)
        fail(s.section, s.key, "missing; required when case.dimension = 3 and column.shape = \"box\", " + allowed_text(s));
      c.depth = 0.0;
    } else if (key == "column.radius") {
      if (c.shape == "cylinder") fail(s.section, s.key, "missing; required when column.shape = \"cylinder\", " + allowed_text(s));
      c.radius = 0.0;
    } else if (key == "bed.width") {
      if (c.surface) return;  // the DEM's extent across (resolve_terrain)
      c.bed_width = c.dimension == 3 ? (c.shape == "cylinder" ? c.length : c.depth) : 0.0;
    } else if (key == "bed.side_walls") {
      c.side_walls = c.dimension == 3 && c.shape == "box" && !c.surface;
    } else if (key == "material.pressure") {
      c.pressure = Material::defaults_of(c.material_model).pressure;
    } else if (key == "numerics.diffusion") {
      c.diffusion = Material::defaults_of(c.material_model).diffusion;
    } else if (key == "numerics.av_alpha") {
      c.av_alpha = Material::defaults_of(c.material_model).av_alpha;
    } else if (key == "numerics.av_pairs") {
      c.av_pairs = Material::defaults_of(c.material_model).av_pairs;
    } else if (key == "bed.surface_resample") {
      if (!c.surface) c.surface_resample = c.particle_spacing;  // (with a DEM: resolve_terrain)
    } else if (key == "material.critical_density") {
      c.critical_density = c.density;
    } else if (key == "numerics.density") {
      c.density_update = c.pressure == "state" ? "continuity" : "summation";
    } else if (key == "numerics.density_diffusion") {
      c.density_diffusion = c.pressure == "state" ? 0.1 : 0.0;
    } else if (key == "numerics.contact_threshold") {
      c.contact_threshold = c.pressure == "state" ? 0.0 : 0.02;
    } else if (key == "numerics.eta_min") {
      // eta_max is computed before eta_min when both are defaults (schema order)
      c.eta_min = 1e-3 * c.eta_max;
    }
  }

  void check_consistency(Case& c) const {
    if (c.output_interval > c.end_time)
      fail("case", "output_interval", fmt::format("{} s is longer than case.end_time = {} s; allowed: 0 < value <= end_time",
                                                  c.output_interval, c.end_time));
    for (char ch : c.name)
      if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.'))
        fail("case", "name", "\"" + printable(c.name) + "\" has a character other than letters, digits, _ - .");
    if (c.name.size() > 100)
      fail("case", "name", fmt::format("is {} characters long; allowed: at most 100 (it names files)", c.name.size()));
    if (c.name.empty()) fail("case", "name", "is empty; allowed: letters, digits, _ - .");
    if (c.dilatancy_angle > c.friction_angle)
      fail("material", "dilatancy_angle", fmt::format("{} deg exceeds friction_angle = {} deg; allowed: 0 <= ψ <= φ",
                                                      c.dilatancy_angle, c.friction_angle));
    if (c.dimension == 2) {
      const std::pair<const char*, bool> three_d_only[] = {
          {"shape", c.shape != "box"}, {"depth", c.depth > 0.0}, {"radius", c.radius > 0.0}};
      for (const auto& [key, set] : three_d_only)
        if (set) fail("column", key, "is for 3D only; allowed: set case.dimension = 3, or leave the key out in 2D");
    }
    const bool release = c.has_release();
    if (c.dimension == 3 && c.shape == "box" && !release && !(c.depth > 0.0))
      fail("column", "depth", "is 0; allowed: 0 < value <= 1000 [m] (required when case.dimension = 3)");
    if (c.shape == "cylinder" && !(c.radius > 0.0))
      fail("column", "radius", "is 0; allowed: 0 < value <= 1000 [m] (required when column.shape = \"cylinder\")");
    if (c.setup == "simple_shear" && c.dimension == 3 && c.shape != "box")
      fail("column", "shape", "\"" + c.shape + "\" is not allowed for setup = \"simple_shear\"; allowed: \"box\"");
    const double dx = c.particle_spacing;
    double min_extent = std::min(c.width, c.height);
    if (c.dimension == 3) min_extent = std::min(min_extent, c.column_across());
    if (release) {
      if (dx > c.release_thickness / 2.0)
        fail("numerics", "particle_spacing", fmt::format("{} m leaves fewer than 2 particles in the release's depth "
                                                         "({} m); allowed: value <= {} m", dx, c.release_thickness,
                                                         c.release_thickness / 2.0));
    } else if (dx > min_extent / 4.0)
      fail("numerics", "particle_spacing", fmt::format("{} m leaves fewer than 4 particles across the column "
                                                       "({} m); allowed: value <= {} m", dx, min_extent, min_extent / 4.0));
    double cells = (c.length + c.runout_length + 2 * c.wall_height) * c.wall_height / (dx * dx);
    if (c.dimension == 3) cells *= (c.bed_width + 6 * dx) / dx;
    if (release) cells = c.length * c.bed_width / (dx * dx) * std::ceil(2.0 * c.smoothing_ratio);  // the dummies
    if (cells > 5e7)
      fail("numerics", "particle_spacing", fmt::format("{} m would need about {:.2g} particles; allowed: at most 5e7", dx, cells));
    auto near_integer = [](double v) { return std::abs(v - std::round(v)) < 1e-6 * std::max(1.0, v); };
    if (!release && (!near_integer(c.width / dx) || !near_integer(c.height / dx)))
      fail("numerics", "particle_spacing", fmt::format("{} m does not divide column.width = {} m and column.height = {} m "
                                                       "into whole particles", dx, c.width, c.height));
    if (c.dimension == 3 && c.shape == "box" && !near_integer(c.depth / dx))
      fail("numerics", "particle_spacing", fmt::format("{} m does not divide column.depth = {} m into whole particles", dx, c.depth));
    if (c.dimension == 3 && c.side_walls && !near_integer(c.bed_width / dx))
      fail("numerics", "particle_spacing", fmt::format("{} m does not divide bed.width = {} m into whole particles "
                                                       "(the side walls stand at its edges)", dx, c.bed_width));
    if (c.setup == "collapse" && !release) {
      if (c.length < c.position + c.width)
        fail(c.profile.empty() ? "bed" : "column", c.profile.empty() ? "length" : "position",
             fmt::format("the column's base [{}, {}] m along the bed runs past the bed's end ({} m); allowed: "
                         "column.position + column.width <= {} m", c.position, c.position + c.width, c.length, c.length));
      if (c.position > 0.0 && c.shape == "cylinder")
        fail("column", "position", "is for a box column (a cylinder stands in the middle of the bed); allowed: 0");
      if (!c.profile.empty()) check_profile(c);
      if (c.runout_length > 0.0 && c.inclination > 45.0)
        fail("bed", "runout_length", fmt::format("follows a slope of {} deg: a kink sharper than 45 deg; allowed: "
                                                 "bed.inclination <= 45 with a run-out zone", c.inclination));
      if (c.runout_length > 0.0 && c.runout_length < 2.0 * c.smoothing_length())
        fail("bed", "runout_length", fmt::format("{} m is shorter than the kernel support 2h = {} m; allowed: 0, or at "
                                                 "least 2h", c.runout_length, 2.0 * c.smoothing_length()));
      if (c.front_wall && (c.position > 0.0 || !c.profile.empty()))
        fail("bed", "front_wall", "closes a column standing against the back wall of a straight bed; allowed: false "
                                  "with column.position > 0 or a bed.profile");
      if (c.dimension == 3 && c.bed_width < c.column_across() - 1e-9 * c.bed_width)
        fail("bed", "width", fmt::format("{} m is narrower than the column ({} m across); allowed: value >= {} m", c.bed_width,
                                         c.column_across(), c.column_across()));
      if (c.dimension == 3 && c.shape == "cylinder" && c.length < c.width)
        fail("bed", "length", fmt::format("{} m is shorter than the cylinder's diameter {} m", c.length, c.width));
      if (c.wall_height < c.height)
        fail("bed", "wall_height", fmt::format("{} m is lower than column.height = {} m; allowed: value >= column.height", c.wall_height, c.height));
    }
    // Explicit diffusion of the stress, D = ζ h c_p over Δt = C_cfl h/c_p: D Δt/h² = ζ C_cfl. Measured on
    // the block: 0.1 runs, 0.4 blows up at once (a von Neumann bound for the SPH Laplacian is ≈ 0.17).
    if (c.stress_diffusion * c.cfl > 0.1)
      fail("numerics", "stress_diffusion", fmt::format("{} with cfl = {} exceeds the explicit diffusion limit; allowed: "
                                                       "stress_diffusion × cfl <= 0.1 (here value <= {:.3g})",
                                                       c.stress_diffusion, c.cfl, 0.1 / c.cfl));
    if (c.channel_width > 0.0 && c.dimension != 2)
      fail("bed", "channel_width", "is for 2D (a 3D run has its side walls: bed.side_walls); allowed: 0 in 3D");
    if (c.side_wall_friction_angle > 0.0 && !(c.channel_width > 0.0))
      fail("bed", "side_wall_friction_angle", "is set without bed.channel_width; allowed: 0, or give the width");
    if (c.density_diffusion * c.cfl > 0.1)
      fail("numerics", "density_diffusion", fmt::format("{} with cfl = {} exceeds the explicit diffusion limit; allowed: "
                                                        "density_diffusion × cfl <= 0.1 (here value <= {:.3g})",
                                                        c.density_diffusion, c.cfl, 0.1 / c.cfl));
    if (c.density_diffusion > 0.0 && c.density_update == "summation")
      fail("numerics", "density_diffusion", "acts on the continuity density; allowed: 0 with numerics.density = "
                                            "\"summation\"");
    if (c.eta_min > c.eta_max)
      fail("numerics", "eta_min", fmt::format("{} Pa s exceeds eta_max = {} Pa s; allowed: 0 <= eta_min <= eta_max", c.eta_min, c.eta_max));
    if (!(c.critical_density >= 0.5 * c.density && c.critical_density <= 2.0 * c.density))
      fail("material", "critical_density", fmt::format("{} kg/m^3 is far from material.density = {} kg/m^3 (the "
                                                       "reference the step and the checks use); allowed: 0.5 to 2 "
                                                       "times it", c.critical_density, c.density));
    // The model's own checks (errors name its keys), once.
    const Material m = Material::from_case(c);
    // The initial stress must lie inside the yield surface (c = 0: K₀ between the active and
    // passive bounds), otherwise the first step would silently return-map it.
    const double k0 = c.setup == "collapse" ? c.k0 : c.shear_k0;
    const double pv = c.setup == "collapse" ? c.density * c.gravity * c.height : c.shear_pressure;
    Tensor3 s0 = Tensor3::Zero();
    s0(0, 0) = s0(2, 2) = -k0 * pv;
    s0(1, 1) = -pv;
    Tensor3 dev = s0;
    dev.diagonal().array() -= s0.trace() / 3.0;
    if (pv > 0 && std::sqrt(0.5 * dev.squaredNorm()) - m.yield_stress(s0) > 1e-9 * pv)
      fail(c.setup == "collapse" ? "column" : "shear", "k0",
           fmt::format("{} puts the initial stress outside the yield surface of {} for friction_angle = {} deg; "
                       "allowed: a K₀ closer to 1", k0, m.name(), c.friction_angle));
  }

  // A profile the dummy layers can follow at this spacing, with the column on one straight segment.
  void check_profile(const Case& c) const {
    const char* key = c.profile_file.empty() ? "profile" : "profile_file";
    const double support = 2.0 * c.smoothing_length();
    double s = 0.0;
    for (std::size_t k = 1; k < c.profile.size(); ++k) {
      const double dx = c.profile[k][0] - c.profile[k - 1][0], dy = c.profile[k][1] - c.profile[k - 1][1];
      const double len = std::hypot(dx, dy);
      if (len < support)
        fail("bed", key, fmt::format("segment {} (points {}–{}) is {:.4g} m long, shorter than the kernel support 2h = "
                                     "{:.4g} m; allowed: segments at least 2h long at this spacing", k, k, k + 1, len,
                                     support));
      if (k + 1 < c.profile.size()) {
        const double ex = c.profile[k + 1][0] - c.profile[k][0], ey = c.profile[k + 1][1] - c.profile[k][1];
        const double turn = std::abs(std::atan2(dx * ey - dy * ex, dx * ex + dy * ey)) * 180.0 / M_PI;
        if (turn > 45.0)
          fail("bed", key, fmt::format("the kink at point {} turns by {:.3g} deg; allowed: at most 45 deg (the dummy "
                                       "layers follow the bed)", k + 1, turn));
      }
      const double a = c.position, b = c.position + c.width;
      if (a < s + len && b > s && (a < s - 1e-9 || b > s + len + 1e-9))
        fail("column", "position", fmt::format("the column's base [{:.4g}, {:.4g}] m along the bed crosses the kink at "
                                               "{:.4g} m; allowed: a base on one straight segment of bed.{}", a, b,
                                               a < s ? s : s + len, key));
      s += len;
    }
  }

  // The choices as enums, once: hot code never compares strings.
  static void parse_choices(Case& c) {
    auto condition = [](const std::string& v) {
      return v == "free-slip" ? BedCondition::free_slip : v == "friction" ? BedCondition::friction : BedCondition::no_slip;
    };
    c.setup_kind = c.setup == "simple_shear" ? Setup::simple_shear : Setup::collapse;
    c.bed_condition = condition(c.condition);
    // A DEM has no side walls; its dummies' normals lean across (z), which the solver would take for
    // a side wall's (Solver::condition_of): they carry the bed's condition.
    c.side_wall_condition = c.surface ? c.bed_condition : condition(c.side_condition);
    c.column_shape = c.shape == "cylinder" ? ColumnShape::cylinder : ColumnShape::box;
    c.kernel_type = parse_kernel(c.kernel);
    c.diffusion_model = parse_diffusion(c.diffusion);
    c.corrected_gradient = c.velocity_gradient == "corrected";
    c.summation_density = c.density_update == "summation";
  }

  void fill_resolved(Case& c) const {
    for (const auto& s : schema()) {
      if (!c.resolved.contains(s.section)) c.resolved.insert(s.section, toml::table{});
      toml::table& t = *c.resolved[s.section].as_table();
      std::visit(
          [&](auto member) {
            using T = std::remove_reference_t<decltype(c.*member)>;
            if constexpr (std::is_same_v<T, Points>) {
              toml::array a;
              for (const auto& q : c.*member) a.push_back(toml::array{q[0], q[1]});
              t.insert_or_assign(s.key, std::move(a));
            } else {
              t.insert_or_assign(s.key, c.*member);
            }
          },
          s.field);
    }
  }

  std::string source_;
  std::map<std::string, std::string> origin_;
};

}  // namespace

std::pair<std::string, std::string> parse_override(const std::string& arg) {
  const auto eq = arg.find('=');
  const auto dot = arg.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot > eq || dot == 0 || dot + 1 == eq)
    throw Error("--set " + arg + ": expected section.key=value, e.g. --set numerics.particle_spacing=0.004");
  return {arg.substr(0, eq), arg.substr(eq + 1)};
}

// toml++ builds (and walks, recursively) one table per dot of a dotted key: a key thousands of
// levels deep overflows the stack. gransph's keys are two levels deep; refuse anything deeper
// than 64 before parsing: the dots of one key, outside strings, counted from the start of its line,
// a '{' or a ',' to its '=' (keys cannot span lines; a float in an array adds one dot at most).
static void check_key_depth(const std::string& text, const std::string& source_name) {
  constexpr int max_depth = 64;
  int line = 1, dots = 0;
  char quote = 0;       // inside a one-line string: its quote character
  bool multi = false;   // inside a multi-line string
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    const bool triple = i + 2 < text.size() && (ch == '"' || ch == '\'') && text[i + 1] == ch && text[i + 2] == ch;
    if (ch == '\n') {
      ++line, dots = 0;
      if (!multi) quote = 0;
    } else if (multi) {
      if (triple && ch == quote) multi = false, quote = 0, i += 2;
    } else if (quote) {
      if (ch == '\\' && quote == '"') ++i;
      else if (ch == quote) quote = 0;
    } else if (triple) {
      multi = true, quote = ch, i += 2;
    } else if (ch == '"' || ch == '\'') {
      quote = ch;
    } else if (ch == '#') {
      while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
    } else if (ch == '=' || ch == '{' || ch == ',') {
      dots = 0;
    } else if (ch == '.' && ++dots > max_depth) {
      throw CaseError(source_name, "", fmt::format("line {}: a key nested more than {} levels deep; allowed: "
                                                   "[section] key = value (a dotted key at most {} levels)",
                                                   line, max_depth, max_depth));
    }
  }
}

Case load_case_from_string(const std::string& text, const std::string& source_name, const Overrides& overrides) {
  toml::table raw;
  check_key_depth(text, source_name);
  try {
    raw = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    const auto& where = e.source().begin;
    throw CaseError(source_name, "", fmt::format("line {}, column {}: not valid TOML: {}", where.line, where.column,
                                                 std::string(e.description())));
  }
  return Loader(source_name, overrides).load(std::move(raw), overrides);
}

Case load_case(const std::string& path, const Overrides& overrides) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw CaseError(path, "", "cannot read the case file: no such file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CaseError(path, "", "cannot read the case file");
  std::stringstream ss;
  ss << in.rdbuf();
  return load_case_from_string(ss.str(), path, overrides);
}

std::string to_toml(const Case& c) {
  std::stringstream ss;
  ss << "# resolved case (every key, defaults filled in) from " << c.file << "\n";
  for (const auto& sec : sections()) {
    ss << "\n[" << sec << "]\n";
    for (const auto& spec : schema()) {
      if (sec != spec.section) continue;
      const toml::node* n = c.resolved[sec][spec.key].node();
      std::stringstream v;
      if (n->is_floating_point()) v << fmt::format("{:.10g}", n->as_floating_point()->get());
      else v << toml::toml_formatter{*n};
      const std::string val = v.str();
      // Keep floats visibly floats in TOML.
      std::string out = val;
      if (n->is_floating_point() && out.find_first_of(".eEn") == std::string::npos) out += ".0";
      ss << spec.key << " = " << out << "\n";
    }
  }
  return ss.str();
}

std::vector<KeyDoc> schema_documentation() {
  std::vector<KeyDoc> out;
  for (const auto& s : schema())
    out.push_back({s.section, s.key, type_name(s.field), s.unit, default_text(s.def), allowed_text(s), s.doc});
  return out;
}

}  // namespace gransph
