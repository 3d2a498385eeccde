#pragma once
// A case: the physics and numerics of one run, loaded from TOML, validated against the schema in
// case/schema.cpp (every key: type, unit, default, allowed range), with `--set` overrides.
#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <toml++/toml.h>

#include "material/diffusion.hpp"
#include "sph/kernel.hpp"

namespace gransph {

class Bed;
class Surface;
struct Raster;

enum class Setup { collapse, simple_shear };
enum class BedCondition { no_slip, free_slip, friction };
enum class ColumnShape { box, cylinder };

struct Case {
  std::string file;      // where it came from
  toml::table resolved;  // every key with its value or default, as run

  // [case]
  std::string name, setup;  // setup: "collapse" | "simple_shear"
  int dimension;            // 2 (plane strain) or 3
  double end_time, output_interval;
  bool stop_at_rest;
  double rest_speed, rest_duration;
  double checkpoint_interval;
  bool slip_surfaces;     // extract the slip surfaces after the run (2D)
  double slip_threshold;  // their plastic-strain iso-value
  // [material]
  std::string material_model;  // material.model: a name of Material::names()
  double density, youngs_modulus, poisson_ratio, friction_angle, dilatancy_angle, cohesion;
  std::string pressure;     // "rate" (I&G 3 with the tension cut-off) | "state" (from ρ, docs/method.md §6.1)
  double critical_density;  // ρ_c of the state pressure
  std::string dp_fit;       // Drucker–Prager's α_φ: "plane_strain" (Bui) | "simple_shear" (tan φ/3)
  // μ(I): φ₂, I₀, the grain diameter d and the grain density ρ_s
  double dynamic_friction_angle, inertial_number_scale, grain_diameter, grain_density;
  // [column]
  double width, height, k0;
  std::string shape;     // "box" | "cylinder" (3D)
  double depth, radius;  // 3D: the box's extent across the channel; the cylinder's radius
  double position;       // arc length along the bed of the column's upslope face
  // [bed]
  double inclination, length, bed_friction_angle, wall_height;
  std::string condition;  // "no-slip" | "free-slip" | "friction"
  bool front_wall, back_wall;
  bool periodic;  // the material and the bed repeat every bed.length along the bed (docs/method.md §3.5)
  // A terrain profile: the bed through these world points (x, y) [m] (empty: a straight bed of
  // bed.length at bed.inclination), inline or from the CSV file bed.profile_file.
  std::vector<std::array<double, 2>> profile;
  std::string profile_file;
  double runout_length;  // a horizontal run-out zone after a straight bed (a flume), 0: none
  double bed_width;             // 3D: the bed's extent across (z)
  bool side_walls;              // 3D: walls at z = 0 and z = bed_width
  double channel_width;         // 2D: the width W of a quasi-2D channel whose side walls grip (0: none)
  double side_wall_friction_angle;  // their friction angle δ_w
  std::string side_condition;   // their condition
  // A DEM (3D terrain): bed.surface_file, cropped to bed.surface_window ([[xmin, ymin], [xmax,
  // ymax]] in its map coordinates; empty: the whole raster), resampled every bed.surface_resample.
  std::string surface_file;
  std::vector<std::array<double, 2>> surface_window;
  double surface_resample;
  // [release] on a DEM: the polygon (map coordinates), the depth normal to the slope, or the
  // sliding surface's raster (the depth then the difference of the two).
  std::vector<std::array<double, 2>> release_polygon;
  std::string release_polygon_file;
  double release_depth;
  std::string release_surface_file;
  // Built once by the loader: the bed's surface (with a sliding surface: the lower of the two), the
  // DEM as given (the release's top, with a sliding surface), the release's largest thickness.
  std::shared_ptr<const Surface> surface;
  std::shared_ptr<const Raster> release_top;
  double release_thickness = 0;
  double release_volume = 0;  // from the rasters: the polygon's area × the mean vertical thickness over its cells [m³]
  // The bed, built once by the loader from the keys above (bed/bed.hpp): the straight bed, the
  // profile, or the DEM's surface. What it implies (a profile's inclination and length, a DEM's
  // extent) is asked of it: the keys keep what the file said (see implied_by_bed).
  std::shared_ptr<const Bed> bed;
  bool has_release() const { return !release_polygon.empty(); }

  // [numerics]
  double particle_spacing, smoothing_ratio;
  std::string kernel, diffusion, velocity_gradient, density_update;
  double eta_min, eta_max;
  double cfl, cfl_viscous, cfl_force, gravity;
  double substep_increment;  // Λ_max of the stress sub-steps
  int max_substeps;
  double av_alpha, av_beta, contact_threshold;
  std::string av_pairs;  // the artificial viscosity on "approaching" pairs (Monaghan) or on "all"
  std::string av_reconstruction;  // "none" | "linear": on the jump the velocity gradients leave (M42)
  double stress_diffusion;  // ζ of the stress diffusion (Feng et al. 2021)
  double density_diffusion;  // δ of the δ-SPH density diffusion (Molteni & Colagrossi 2009)
  int reorder_interval;
  // [shear]
  double shear_rate, shear_pressure, shear_k0;
  // [parallel]
  std::string decomposition;  // under mpirun: "slabs" | "rcb" (parallel/cuts.hpp)

  // The choices, parsed once at load (the strings above are what the file said).
  Setup setup_kind;
  BedCondition bed_condition, side_wall_condition;
  ColumnShape column_shape;
  KernelType kernel_type;
  Diffusion diffusion_model;
  bool corrected_gradient, summation_density;

  // derived
  double smoothing_length() const { return smoothing_ratio * particle_spacing; }
  // The column's extent across in 3D (the box's depth, the cylinder's diameter).
  double column_across() const { return column_shape == ColumnShape::cylinder ? 2.0 * radius : depth; }
};

using Overrides = std::vector<std::pair<std::string, std::string>>;  // "section.key", "value"

// Parses "section.key=value" as given on the command line (error names the argument).
std::pair<std::string, std::string> parse_override(const std::string& arg);

// Load, apply overrides, validate, fill defaults. Throws CaseError naming file and key.
Case load_case(const std::string& path, const Overrides& overrides = {});
Case load_case_from_string(const std::string& text, const std::string& source_name,
                           const Overrides& overrides = {});

// The [bed] keys a profile or a DEM sets, with the values its Bed gives them (none for a straight
// bed): the resolved case shows them, and a file may give them only with those values.
std::vector<std::pair<const char*, double>> implied_by_bed(const Case& c);

// The case's Bed, to share; throws std::logic_error for a Case that did not come from the loader.
const std::shared_ptr<const Bed>& bed_of(const Case& c);

// The resolved case as TOML text (what `gransph check` prints).
std::string to_toml(const Case& c);

// Documentation of every key, one line each: "section.key  type  unit  default  range  text".
struct KeyDoc {
  std::string section, key, type, unit, default_value, allowed, doc;
};
std::vector<KeyDoc> schema_documentation();

}  // namespace gransph
