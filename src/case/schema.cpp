#include "case/schema.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "bed/bed.hpp"
#include "material/material.hpp"
#include "reference/analytic.hpp"
#include "reference/slip.hpp"

namespace gransph::schema {

const std::vector<Spec>& table() {
  static const std::vector<Spec> s = {
      // [case]
      {"case", "name", &Case::name, Computed{"the case file's name without .toml",
       [](Case& c, const Spec&, const Context& x) {
         c.name = std::filesystem::path(x.source).stem().string();
         if (c.name.empty()) c.name = "case";
       }}, "", -inf, inf, false, false, {},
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
       "extract the slip surfaces at the end of the run (as `gransph slip OUTDIR`: slip/*.vtp (2D: lines, and *.csv; "
       "3D: iso-surfaces), <name>_slip.pvd, the onset's failure plane in run.json)"},
      {"case", "slip_threshold", &Case::slip_threshold, reference::default_slip_threshold, "", 0.0, inf, true, false, {},
       "accumulated plastic strain whose iso-line (3D: iso-surface) is the slip surface: 25 × the elastic strain at yield (~0.002), above "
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
      {"material", "pressure", &Case::pressure, Computed{"the model's: \"rate\" for drucker_prager, \"state\" for mu_i",
       [](Case& c, const Spec&, const Context&) { c.pressure = Material::defaults_of(c.material_model).pressure; }}, "", -inf, inf,
       false, false, {"rate", "state"},
       "rate: the pressure of Hooke's rate form with the tension cut-off (I&G 3, Bui et al. 2008); state: "
       "p = K max(0, ρ/ρ_c − 1) from the carried density, σ = 0 below ρ_c (docs/method.md §6.1)"},
      {"material", "critical_density", &Case::critical_density, Computed{"material.density",
       [](Case& c, const Spec&, const Context&) { c.critical_density = c.density; }}, "kg/m^3", 1.0, 1e5,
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
      {"column", "width", &Case::width, Computed{"required, but 2 × column.radius for a cylinder (unused with a release)",
       [](Case& c, const Spec& s, const Context& x) {
         if (c.has_release()) c.width = c.release_thickness;  // not used: the release is the material
         else if (c.shape != "cylinder") missing(s, x);
         else c.width = 2.0 * c.radius;  // radius is given (else its own default fails below)
       }}, "m", 0.0, 1e3, true, false, {},
       "column (or shear block) extent along the bed"},
      {"column", "height", &Case::height, Computed{"required, but the release's thickness with a [release]",
       [](Case& c, const Spec& s, const Context& x) {
         if (!c.has_release()) missing(s, x);
         c.height = c.release_thickness;  // for the defaults that follow from it (eta_max, the wall height)
       }}, "m", 0.0,
       1e3, true, false, {},
       "column (or shear block) extent normal to the bed"},
      {"column", "k0", &Case::k0, Computed{"1 - sin(friction_angle)",
       [](Case& c, const Spec&, const Context&) { c.k0 = 1.0 - std::sin(c.friction_angle * reference::degree); }}, "", 0.0, 2.0, false, false, {},
       "initial lateral stress ratio K₀ = σ_h/σ_v (σ_zz too)"},
      {"column", "shape", &Case::shape, "box", "", -inf, inf, false, false, {"box", "cylinder"},
       "3D: a box [0, width] × [0, height] × across [0, depth], or a cylinder of column.radius and column.height "
       "standing in the middle of the bed (no walls: an axisymmetric collapse)"},
      {"column", "depth", &Case::depth, Computed{"required when case.dimension = 3 and shape = \"box\"",
       [](Case& c, const Spec& s, const Context& x) {
         if (c.dimension == 3 && c.shape == "box" && !c.surface)
           x.fail(s.section, s.key, "missing; required when case.dimension = 3 and column.shape = \"box\", " + allowed_text(s));
         c.depth = 0.0;
       }}, "m", 0.0, 1e3,
       false, false, {}, "3D box: the column's extent across the bed (z)"},
      {"column", "radius", &Case::radius, Computed{"required when shape = \"cylinder\"",
       [](Case& c, const Spec& s, const Context& x) {
         if (c.shape == "cylinder") x.fail(s.section, s.key, "missing; required when column.shape = \"cylinder\", " + allowed_text(s));
         c.radius = 0.0;
       }}, "m", 0.0, 1e3, false, false,
       {}, "cylinder: the column's radius"},
      {"column", "position", &Case::position, 0.0, "m", 0.0, 1e4, false, false, {},
       "arc length along the bed of the column's upslope face (0: against the back wall)"},
      // [bed]
      {"bed", "inclination", &Case::inclination, 0.0, "deg", 0.0, 80.0, false, false, {},
       "bed angle θ from the horizontal; material runs down the slope"},
      {"bed", "profile", &Case::profile, Computed{"bed.profile_file, else none (a straight bed)",
       [](Case&, const Spec&, const Context&) { /* read from bed.profile_file, if any, by the loader */ }}, "m", -inf, inf, false,
       false, {}, "terrain (2D): the bed through these world points [[x, y], ...], x increasing, from the foot of the "
                  "back wall; sets bed.inclination (of its first segment) and bed.length (its arc length)"},
      {"bed", "profile_file", &Case::profile_file, "", "", -inf, inf, false, false, {},
       "bed.profile from a CSV file of x,y rows [m] (a header line allowed), relative to the case file"},
      {"bed", "length", &Case::length, Computed{"required when setup = collapse, unless bed.profile",
       [](Case& c, const Spec& s, const Context& x) {
         if (!c.profile.empty() || c.surface) return;  // the profile's arc length, a DEM's extent (implied_by_bed)
         if (c.setup == "collapse") x.fail(s.section, s.key, "missing; required when setup = \"collapse\", " + allowed_text(s));
         c.length = c.width;
       }}, "m", 0.0, 1e4, true,
       false, {}, "bed length from the back wall; a particle passing its end stops the run"},
      {"bed", "condition", &Case::condition, "no-slip", "", -inf, inf, false, false,
       {"no-slip", "free-slip", "friction"}, "bed and wall condition"},
      {"bed", "friction_angle", &Case::bed_friction_angle, Computed{"material.friction_angle",
       [](Case& c, const Spec&, const Context&) { c.bed_friction_angle = c.friction_angle; }}, "deg", 0.0, 89.0,
       false, false, {}, "Coulomb bed friction angle δ (condition = friction)"},
      {"bed", "wall_height", &Case::wall_height, Computed{"1.2 * column.height",
       [](Case& c, const Spec&, const Context&) { c.wall_height = 1.2 * c.height; }}, "m", 0.0, 1e4, true, false, {},
       "height of the back wall (and front wall)"},
      {"bed", "front_wall", &Case::front_wall, false, "", -inf, inf, false, false, {},
       "close the column's front with a wall too (a box: the column at rest)"},
      {"bed", "runout_length", &Case::runout_length, 0.0, "m", 0.0, 1e4, false, false, {},
       "a horizontal run-out zone this long after the straight bed (a flume: the slope at bed.inclination, then level); "
       "0: none"},
      {"bed", "back_wall", &Case::back_wall, true, "", -inf, inf, false, false, {},
       "a wall at the bed's start (s = 0); false: the bed just begins there"},
      {"bed", "periodic", &Case::periodic, false, "", -inf, inf, false, false, {},
       "periodic along the bed: the layer and the bed repeat every bed.length (an infinite layer on a plane, e.g. "
       "steady flow down an incline; docs/method.md §3.5); needs a straight bed without walls across it "
       "(bed.back_wall = false), the column filling it (column.position = 0, column.width = bed.length), one rank; "
       "the layer starts in the infinite slope's equilibrium, σ_tn = ρ g sin θ · depth"},
      {"bed", "width", &Case::bed_width, Computed{"column.depth (box), bed.length (cylinder)",
       [](Case& c, const Spec&, const Context&) {
         if (c.surface) return;  // the DEM's extent across (implied_by_bed)
         c.bed_width = c.dimension == 3 ? (c.shape == "cylinder" ? c.length : c.depth) : 0.0;
       }}, "m", 0.0, 1e4, false,
       false, {}, "3D: the bed's extent across (z from 0); the box column lies in its middle"},
      {"bed", "side_walls", &Case::side_walls, Computed{"true for a box, false for a cylinder",
       [](Case& c, const Spec&, const Context&) { c.side_walls = c.dimension == 3 && c.shape == "box" && !c.surface; }}, "", -inf, inf, false,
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
      {"bed", "surface_window", &Case::surface_window, Computed{"the whole raster",
       [](Case&, const Spec&, const Context&) { /* empty: the whole raster */ }}, "m", -inf, inf, false, false, {},
       "a crop of bed.surface_file [[xmin, ymin], [xmax, ymax]] in the raster's map coordinates (its CRS)"},
      {"bed", "surface_resample", &Case::surface_resample, Computed{"numerics.particle_spacing",
       [](Case& c, const Spec&, const Context&) {
         if (!c.surface) c.surface_resample = c.particle_spacing;  // (with a DEM: case/terrain.cpp)
       }}, "m", 0.0, 1e4, true,
       false, {}, "the spacing the DEM is resampled at, in the frame of its mean plane: the surface the dummy layers "
                  "follow (bilinear between these nodes); coarser smooths the ground"},
      // [release]
      {"release", "polygon", &Case::release_polygon, Computed{"release.polygon_file, else none",
       [](Case&, const Spec&, const Context&) { /* read from release.polygon_file, if any, by case/terrain.cpp */ }}, "m", -inf, inf, false,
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
       Computed{"\"summation\" with material.pressure = \"rate\", \"continuity\" with \"state\"",
       [](Case& c, const Spec&, const Context&) {
         c.density_update = c.pressure == "state" ? "continuity" : "summation";
       }}, "", -inf, inf,
       false, false, {"summation", "continuity"},
       "continuity: Dρ/Dt = Σ m_b u_ab·∇W (I&G 1); summation: Σ m_b W_ab with the free-surface form "
       "ρ_Σ + max(0, ρ_prev − ρ_Σ) ρ₀/ρ_prev (no drift of density against particle spacing)"},
      {"numerics", "diffusion", &Case::diffusion, Computed{"the model's: \"dp\" for drucker_prager, \"artificial_viscosity\" for mu_i",
       [](Case& c, const Spec&, const Context&) { c.diffusion = Material::defaults_of(c.material_model).diffusion; }}, "", -inf, inf,
       false, false,
       {"dp", "mc", "eta0", "none", "artificial_viscosity"},
       "stabilisation: dp (Drucker–Prager η, I&G), mc (Mohr–Coulomb η), eta0 (μ_eΔt), none, or Monaghan artificial viscosity"},
      {"numerics", "eta_max", &Case::eta_max, Computed{"(κ + α_φ ρ g cosθ H) / (4 √(g/H)): η_DP at the column base (θ: the bed under it) at |ε̇| = 2√(g/H); simple shear: τ_y/γ̇",
       [](Case& c, const Spec&, const Context&) {
         // The Drucker–Prager coefficient (I&G 15) at the column's base, p = ρ g_n H, strained at
         // |ε̇| = 2√(g/H) — the collapse's own time scale √(H/g); independent of Δx so that a
         // resolution study refines the discretisation, not the physics. (Simple shear: τ_y/γ̇.)
         // The model's yield stress (I&G 15: κ + α_φ p_I, p_I = −I₁), at I₁ = −3p₀ (simple shear) or
         // at I₁ = −p_base, the vertical stress alone (a diagonal σ, so that its trace is p_base exactly).
         const Material m = Material::from_case(c);
         if (c.setup == "simple_shear") {
           c.eta_max = m.yield_stress(-c.shear_pressure * Tensor3::Identity()) / c.shear_rate;
         } else {
           const double g = std::max(c.gravity, 1e-3);
           const double p_base = c.density * g * std::cos(inclination_under_column(c) * reference::degree) * c.height;
           const Tensor3 base = Eigen::Vector3d(-p_base, 0.0, 0.0).asDiagonal();
           c.eta_max = m.yield_stress(base) / (2.0 * 2.0 * std::sqrt(g / c.height));
         }
       }}, "Pa s",
       0.0, inf, false, false, {}, "upper clip of η (dp, mc)"},
      {"numerics", "eta_min", &Case::eta_min, Computed{"1e-3 * eta_max",
       [](Case& c, const Spec&, const Context&) { c.eta_min = 1e-3 * c.eta_max; /* after eta_max: schema order */ }}, "Pa s", 0.0, inf, false, false, {},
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
      {"numerics", "av_alpha", &Case::av_alpha, Computed{"the model's: 0.1 for drucker_prager, 0.02 for mu_i",
       [](Case& c, const Spec&, const Context&) { c.av_alpha = Material::defaults_of(c.material_model).av_alpha; }}, "", 0.0,
       10.0, false, false, {}, "Monaghan α (diffusion = artificial_viscosity)"},
      {"numerics", "av_pairs", &Case::av_pairs, Computed{"the model's: approaching for drucker_prager, all for mu_i",
       [](Case& c, const Spec&, const Context&) { c.av_pairs = Material::defaults_of(c.material_model).av_pairs; }}, "",
       -inf, inf, false, false, {"approaching", "all"},
       "the pairs the artificial viscosity acts on: approaching (Monaghan 1992: it resists compression only) or all (a "
       "bulk viscosity that resists separation as well, so that a material without tension is not dilated by it)"},
      {"numerics", "av_reconstruction", &Case::av_reconstruction, "none", "", -inf, inf, false, false, {"none", "linear"},
       "none: the artificial viscosity acts on u_ab·x_ab; linear: on what the two particles' velocity gradients leave "
       "of it (a linear field, a steady shear, is left alone; particle-scale noise is damped; docs/method.md M42)"},
      {"numerics", "av_beta", &Case::av_beta, 0.0, "", 0.0, 10.0, false, false, {},
       "Monaghan β (diffusion = artificial_viscosity)"},
      {"numerics", "contact_threshold", &Case::contact_threshold,
       Computed{"0.02 with material.pressure = \"rate\", 0 with \"state\" (its own pressure keeps particles apart)",
       [](Case& c, const Spec&, const Context&) { c.contact_threshold = c.pressure == "state" ? 0.0 : 0.02; }},
       "", 0.0, 1.0, false, false, {},
       "a compressive contact pressure K (ρ/ρ₀ − 1 − threshold) acts where the (summation) density exceeds "
       "ρ₀ by more than this, so stress-free particles cannot clump (0: off; not in I&G, a regularisation)"},
      {"numerics", "stress_diffusion", &Case::stress_diffusion, 0.0, "", 0.0, 10.0, false, false, {},
       "ζ of the stress diffusion Dσ/Dt += ζ h c_p ∇²(σ − σ_hydrostatic) (Feng et al. 2021; 0: off; ζ × cfl ≤ 0.1)"},
      {"numerics", "density_diffusion", &Case::density_diffusion,
       Computed{"0.1 with material.pressure = \"state\", else 0",
       [](Case& c, const Spec&, const Context&) { c.density_diffusion = c.pressure == "state" ? 0.1 : 0.0; }}, "", 0.0, 1.0, false, false, {},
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
      // [parallel]
      {"parallel", "decomposition", &Case::decomposition, Computed{"\"slabs\" in 2D, \"rcb\" in 3D",
       [](Case& c, const Spec&, const Context&) { c.decomposition = c.dimension == 3 ? "rcb" : "slabs"; }}, "", -inf,
       inf, false, false, {"slabs", "rcb"},
       "under mpirun: slabs along the bed, or the boxes of a recursive coordinate bisection (fewer ghosts per rank in "
       "3D: docs/scaling.md); either way cut by weight, re-cut by time, the results the serial run's bit for bit"},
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

std::vector<std::string> sections() {
  std::vector<std::string> out;
  for (const auto& s : table())
    if (std::find(out.begin(), out.end(), s.section) == out.end()) out.push_back(s.section);
  return out;
}

std::vector<std::string> keys_of(const std::string& section) {
  std::vector<std::string> out;
  for (const auto& s : table())
    if (section == s.section) out.push_back(s.key);
  return out;
}

void missing(const Spec& s, const Context& x) {
  x.fail(s.section, s.key, "missing; required, " + allowed_text(s) + " — " + s.doc);
  throw std::logic_error("Context::fail returned");  // it throws
}

double inclination_under_column(const Case& c) {
  if (c.profile.empty() && !c.surface) return c.inclination;  // a straight bed (its Bed comes after the defaults)
  if (c.surface) return c.bed->frame_inclination();
  return c.bed->segment_inclination(c.bed->segment_index(c.position + 0.5 * c.width));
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

}  // namespace gransph::schema
