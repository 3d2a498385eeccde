#include "case/checks.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "bed/bed.hpp"
#include "bed/surface.hpp"
#include "material/material.hpp"
#include "reference/analytic.hpp"

namespace gransph::schema {

namespace {

// The keys of [case] and the column's shape against the dimension.
void check_keys(const Case& c, const Context& x) {
  if (c.output_interval > c.end_time)
    x.fail("case", "output_interval", fmt::format("{} s is longer than case.end_time = {} s; allowed: 0 < value <= end_time",
                                                c.output_interval, c.end_time));
  for (char ch : c.name)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.'))
      x.fail("case", "name", "\"" + printable(c.name) + "\" has a character other than letters, digits, _ - .");
  if (c.name.size() > 100)
    x.fail("case", "name", fmt::format("is {} characters long; allowed: at most 100 (it names files)", c.name.size()));
  if (c.name.empty()) x.fail("case", "name", "is empty; allowed: letters, digits, _ - .");
  if (c.dilatancy_angle > c.friction_angle)
    x.fail("material", "dilatancy_angle", fmt::format("{} deg exceeds friction_angle = {} deg; allowed: 0 <= ψ <= φ",
                                                    c.dilatancy_angle, c.friction_angle));
  if (c.dimension == 2) {
    const std::pair<const char*, bool> three_d_only[] = {
        {"shape", c.shape != "box"}, {"depth", c.depth > 0.0}, {"radius", c.radius > 0.0}};
    for (const auto& [key, set] : three_d_only)
      if (set) x.fail("column", key, "is for 3D only; allowed: set case.dimension = 3, or leave the key out in 2D");
  }
  if (c.dimension == 3 && c.shape == "box" && !c.has_release() && !(c.depth > 0.0))
    x.fail("column", "depth", "is 0; allowed: 0 < value <= 1000 [m] (required when case.dimension = 3)");
  if (c.shape == "cylinder" && !(c.radius > 0.0))
    x.fail("column", "radius", "is 0; allowed: 0 < value <= 1000 [m] (required when column.shape = \"cylinder\")");
  if (c.setup == "simple_shear" && c.dimension == 3 && c.shape != "box")
    x.fail("column", "shape", "\"" + c.shape + "\" is not allowed for setup = \"simple_shear\"; allowed: \"box\"");
}

// The spacing against the column (or the release) and the particle count.
void check_spacing(const Case& c, const Context& x) {
  const bool release = c.has_release();
  const double dx = c.particle_spacing;
  double min_extent = std::min(c.width, c.height);
  if (c.dimension == 3) min_extent = std::min(min_extent, c.column_across());
  if (release) {
    if (dx > c.release_thickness / 2.0)
      x.fail("numerics", "particle_spacing", fmt::format("{} m leaves fewer than 2 particles in the release's depth "
                                                       "({} m); allowed: value <= {} m", dx, c.release_thickness,
                                                       c.release_thickness / 2.0));
  } else if (dx > min_extent / 4.0)
    x.fail("numerics", "particle_spacing", fmt::format("{} m leaves fewer than 4 particles across the column "
                                                     "({} m); allowed: value <= {} m", dx, min_extent, min_extent / 4.0));
  // The bed's extent along (its run-out zone included) and across.
  const double along = c.bed->length(), across = c.surface ? c.surface->width() : c.bed_width;
  double cells = (along + 2 * c.wall_height) * c.wall_height / (dx * dx);
  if (c.dimension == 3) cells *= (across + 6 * dx) / dx;
  if (release) cells = along * across / (dx * dx) * std::ceil(2.0 * c.smoothing_ratio);  // the dummies
  if (cells > 5e7)
    x.fail("numerics", "particle_spacing", fmt::format("{} m would need about {:.2g} particles; allowed: at most 5e7", dx, cells));
  auto near_integer = [](double v) { return std::abs(v - std::round(v)) < 1e-6 * std::max(1.0, v); };
  if (!release && (!near_integer(c.width / dx) || !near_integer(c.height / dx)))
    x.fail("numerics", "particle_spacing", fmt::format("{} m does not divide column.width = {} m and column.height = {} m "
                                                     "into whole particles", dx, c.width, c.height));
  if (c.dimension == 3 && c.shape == "box" && !near_integer(c.depth / dx))
    x.fail("numerics", "particle_spacing", fmt::format("{} m does not divide column.depth = {} m into whole particles", dx, c.depth));
  if (c.dimension == 3 && c.side_walls && !near_integer(c.bed_width / dx))
    x.fail("numerics", "particle_spacing", fmt::format("{} m does not divide bed.width = {} m into whole particles "
                                                     "(the side walls stand at its edges)", dx, c.bed_width));
}

// A collapse's column on its bed.
void check_collapse(const Case& c, const Context& x) {
  if (c.setup != "collapse" || c.has_release()) return;
  // Where the column may stand: up to bed.length on a straight bed (its run-out zone after it), a
  // profile's whole arc length.
  const double end = c.profile.empty() ? c.length : c.bed->length();
  if (end < c.position + c.width)
    x.fail(c.profile.empty() ? "bed" : "column", c.profile.empty() ? "length" : "position",
         fmt::format("the column's base [{}, {}] m along the bed runs past the bed's end ({} m); allowed: "
                     "column.position + column.width <= {} m", c.position, c.position + c.width, end, end));
  if (c.position > 0.0 && c.shape == "cylinder")
    x.fail("column", "position", "is for a box column (a cylinder stands in the middle of the bed); allowed: 0");
  if (!c.profile.empty()) check_profile(c, x);
  if (c.runout_length > 0.0 && c.inclination > 45.0)
    x.fail("bed", "runout_length", fmt::format("follows a slope of {} deg: a kink sharper than 45 deg; allowed: "
                                             "bed.inclination <= 45 with a run-out zone", c.inclination));
  if (c.runout_length > 0.0 && c.runout_length < 2.0 * c.smoothing_length())
    x.fail("bed", "runout_length", fmt::format("{} m is shorter than the kernel support 2h = {} m; allowed: 0, or at "
                                             "least 2h", c.runout_length, 2.0 * c.smoothing_length()));
  if (c.front_wall && (c.position > 0.0 || !c.profile.empty()))
    x.fail("bed", "front_wall", "closes a column standing against the back wall of a straight bed; allowed: false "
                              "with column.position > 0 or a bed.profile");
  if (c.dimension == 3 && c.bed_width < c.column_across() - 1e-9 * c.bed_width)
    x.fail("bed", "width", fmt::format("{} m is narrower than the column ({} m across); allowed: value >= {} m", c.bed_width,
                                     c.column_across(), c.column_across()));
  if (c.dimension == 3 && c.shape == "cylinder" && c.length < c.width)
    x.fail("bed", "length", fmt::format("{} m is shorter than the cylinder's diameter {} m", c.length, c.width));
  if (c.wall_height < c.height)
    x.fail("bed", "wall_height", fmt::format("{} m is lower than column.height = {} m; allowed: value >= column.height", c.wall_height, c.height));
}

// A periodic bed (docs/method.md §3, M40): a straight bed with nothing across it, the column filling
// one period, the period long enough that a particle's images never meet its own support.
void check_periodic(const Case& c, const Context& x) {
  if (!c.periodic) return;
  auto no = [&](const char* section, const char* key, bool set, const char* allowed) {
    if (set) x.fail(section, key, std::string("is set with bed.periodic = true; allowed: ") + allowed);
  };
  no("case", "setup", c.setup != "collapse", "\"collapse\" (a periodic layer)");
  no("bed", "profile", !c.profile.empty(), "a straight bed (no profile)");
  no("bed", "surface_file", c.surface != nullptr, "a straight bed (no DEM)");
  no("bed", "runout_length", c.runout_length > 0.0, "0 (one straight slope)");
  no("bed", "back_wall", c.back_wall, "false (nothing stands across a periodic bed)");
  no("bed", "front_wall", c.front_wall, "false (nothing stands across a periodic bed)");
  no("column", "shape", c.shape != "box", "\"box\"");
  no("column", "position", c.position > 0.0, "0 (the layer fills the period)");
  if (std::abs(c.width - c.length) > 1e-9 * c.length)
    x.fail("column", "width", fmt::format("{} m differs from bed.length = {} m, the period; allowed: column.width = "
                                        "bed.length with bed.periodic = true", c.width, c.length));
  const double support = 2.0 * c.smoothing_length();
  if (c.length < 3.0 * support)
    x.fail("bed", "length", fmt::format("{} m is shorter than three kernel supports (3 × 2h = {:.4g} m), too short a "
                                      "period; allowed: value >= {:.4g} m with bed.periodic = true", c.length,
                                      3.0 * support, 3.0 * support));
}

// The numerical parameters against each other.
void check_numerics(const Case& c, const Context& x) {
  // Explicit diffusion of the stress, D = ζ h c_p over Δt = C_cfl h/c_p: D Δt/h² = ζ C_cfl. Measured on
  // the block: 0.1 runs, 0.4 blows up at once (a von Neumann bound for the SPH Laplacian is ≈ 0.17).
  if (c.stress_diffusion * c.cfl > 0.1)
    x.fail("numerics", "stress_diffusion", fmt::format("{} with cfl = {} exceeds the explicit diffusion limit; allowed: "
                                                     "stress_diffusion × cfl <= 0.1 (here value <= {:.3g})",
                                                     c.stress_diffusion, c.cfl, 0.1 / c.cfl));
  if (c.channel_width > 0.0 && c.dimension != 2)
    x.fail("bed", "channel_width", "is for 2D (a 3D run has its side walls: bed.side_walls); allowed: 0 in 3D");
  if (c.side_wall_friction_angle > 0.0 && !(c.channel_width > 0.0))
    x.fail("bed", "side_wall_friction_angle", "is set without bed.channel_width; allowed: 0, or give the width");
  if (c.density_diffusion * c.cfl > 0.1)
    x.fail("numerics", "density_diffusion", fmt::format("{} with cfl = {} exceeds the explicit diffusion limit; allowed: "
                                                      "density_diffusion × cfl <= 0.1 (here value <= {:.3g})",
                                                      c.density_diffusion, c.cfl, 0.1 / c.cfl));
  if (c.density_diffusion > 0.0 && c.density_update == "summation")
    x.fail("numerics", "density_diffusion", "acts on the continuity density; allowed: 0 with numerics.density = "
                                          "\"summation\"");
  if (c.av_reconstruction != "none" && c.diffusion != "artificial_viscosity")
    x.fail("numerics", "av_reconstruction", fmt::format("\"{}\" shapes the artificial viscosity, which numerics.diffusion = "
                                                      "\"{}\" does not use; allowed: \"none\", or numerics.diffusion = "
                                                      "\"artificial_viscosity\"", c.av_reconstruction, c.diffusion));
  if (c.eta_min > c.eta_max)
    x.fail("numerics", "eta_min", fmt::format("{} Pa s exceeds eta_max = {} Pa s; allowed: 0 <= eta_min <= eta_max", c.eta_min, c.eta_max));
  if (!(c.critical_density >= 0.5 * c.density && c.critical_density <= 2.0 * c.density))
    x.fail("material", "critical_density", fmt::format("{} kg/m^3 is far from material.density = {} kg/m^3 (the "
                                                     "reference the step and the checks use); allowed: 0.5 to 2 "
                                                     "times it", c.critical_density, c.density));
}

// The model's own checks (errors name its keys), and the initial stress inside its yield surface.
void check_material(const Case& c, const Context& x) {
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
    x.fail(c.setup == "collapse" ? "column" : "shear", "k0",
         fmt::format("{} puts the initial stress outside the yield surface of {} for friction_angle = {} deg; "
                     "allowed: a K₀ closer to 1", k0, m.name(), c.friction_angle));
}

}  // namespace


// A profile the dummy layers can follow at this spacing, with the column on one straight segment:
// its segments and kinks as the case's Bed has them.
void check_profile(const Case& c, const Context& x) {
  const char* key = c.profile_file.empty() ? "profile" : "profile_file";
  const Bed& bed = *c.bed;
  const double support = 2.0 * c.smoothing_length();
  for (std::size_t k = 0; k < bed.segments(); ++k) {
    const double s = bed.segment_start(k), len = bed.segment_length(k);
    if (len < support)
      x.fail("bed", key, fmt::format("segment {} (points {}–{}) is {:.4g} m long, shorter than the kernel support 2h = "
                                   "{:.4g} m; allowed: segments at least 2h long at this spacing", k + 1, k + 1, k + 2,
                                   len, support));
    if (k + 1 < bed.segments()) {
      const double turn = std::abs(bed.segment_inclination(k + 1) - bed.segment_inclination(k));
      if (turn > 45.0)
        x.fail("bed", key, fmt::format("the kink at point {} turns by {:.3g} deg; allowed: at most 45 deg (the dummy "
                                     "layers follow the bed)", k + 2, turn));
    }
    const double a = c.position, b = c.position + c.width;
    if (a < s + len && b > s && (a < s - 1e-9 || b > s + len + 1e-9))
      x.fail("column", "position", fmt::format("the column's base [{:.4g}, {:.4g}] m along the bed crosses the kink at "
                                             "{:.4g} m; allowed: a base on one straight segment of bed.{}", a, b,
                                             a < s ? s : s + len, key));
  }
}

void check_consistency(const Case& c, const Context& x) {
  check_keys(c, x);
  check_spacing(c, x);
  check_collapse(c, x);
  check_periodic(c, x);
  check_numerics(c, x);
  check_material(c, x);
}

}  // namespace gransph::schema
