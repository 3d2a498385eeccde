// gransph::render::run — a run's pvd in, one PNG sequence per field out.
#include "gransph/render/render.hpp"

#include "ffmpeg.hpp"
#include "frame_data.hpp"
#include "image_check.hpp"
#include "outline.hpp"
#include "png_file.hpp"
#include "pvd.hpp"
#include "scene.hpp"
#include "slip_files.hpp"

#include "gransph/render/slip.hpp"

#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkPolyData.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

namespace fs = std::filesystem;

namespace gransph::render {
namespace {

constexpr int png_compression = 4;   // zlib level: near level 6's size, much faster
constexpr int mp4_fps = 10;
constexpr double cache_bytes = 128e6;  // keep the first pass's frames in memory up to this

// What each field is called and drawn with. Colour ranges start at 0 (or the sequence's minimum
// when that is below 0), except density's, which spans the sequence's minimum to maximum.
FieldStyle style_of(const std::string& field) {
  if (field == "plastic_strain")
    return {field, "plastic strain", "accumulated plastic strain [-]", ColourMap::viridis, 0, 1, false};
  if (field == "speed") return {field, "speed", "speed [m/s]", ColourMap::plasma, 0, 1, false};
  if (field == "pressure") return {field, "pressure", "pressure p = -tr(σ)/3 [Pa]", ColourMap::inferno, 0, 1, false};
  if (field == "density") return {field, "density", "density ρ [kg/m³]", ColourMap::cividis, 0, 1, false};
  if (field == "displacement")
    return {field, "displacement", "displacement from the start, magnitude [m]", ColourMap::magma, 0, 1, false};
  if (field == "eta")
    return {field, "η", "diffusive term's coefficient η [Pa s]", ColourMap::viridis, 0, 1, false};
  throw std::runtime_error(fmt::format(
      "unknown field '{}' (expected plastic_strain, speed, pressure, density, displacement or eta)", field));
}

bool takes_log(const std::string& field) { return field == "plastic_strain" || field == "eta"; }

void validate(const Options& o) {
  if (o.out_dir.empty()) throw std::runtime_error("no output folder given");
  if (o.fields.empty())
    throw std::runtime_error("no field asked (expected plastic_strain, speed, pressure, density, displacement or eta)");
  for (const auto& f : o.fields) style_of(f);
  if (o.width < 64 || o.height < 64 || o.width > 8192 || o.height > 8192)
    throw std::runtime_error(fmt::format("picture size {}x{} is outside 64x64 .. 8192x8192", o.width, o.height));
  if (o.every < 1) throw std::runtime_error(fmt::format("--every {}: must be 1 or more", o.every));
  if (o.range && !(o.range->first < o.range->second))
    throw std::runtime_error(fmt::format("--range {}:{}: MIN must be below MAX", o.range->first, o.range->second));
  if (o.log && o.range && o.range->first <= 0)
    throw std::runtime_error(fmt::format("--log with --range {}:{}: a log scale needs MIN > 0", o.range->first, o.range->second));
  if (o.clip && ((o.clip->axis != 'x' && o.clip->axis != 'y' && o.clip->axis != 'z') || !std::isfinite(o.clip->value)))
    throw std::runtime_error("--clip: expected AXIS=VALUE with AXIS x, y or z and VALUE a position in metres, e.g. z=0.05");
}

// "clip_z0.05": names the folder and files of a --clip view.
std::string clip_tag(const Clip& c) { return fmt::format("clip_{}{:g}", c.axis, c.value); }

// --slip: the slip surfaces' VTPs, one per frame of `pvd` (extracted first when the folder has none).
Pvd slip_series(const fs::path& out_dir, const Pvd& pvd, bool quiet) {
  const fs::path file = out_dir / (pvd.case_name + "_slip.pvd");
  std::error_code ec;
  if (!fs::exists(file, ec)) {
    SlipOptions so;
    so.out_dir = out_dir.string();
    so.quiet = quiet;
    extract_slip_surfaces(so);
  }
  Pvd slip = read_pvd(file);
  if (slip.frames.size() != pvd.frames.size())
    throw std::runtime_error(fmt::format("{}: lists {} frames, {} lists {}: stale; run `gransph slip {}` again",
                                         file.string(), slip.frames.size(), pvd.path.string(), pvd.frames.size(),
                                         out_dir.string()));
  return slip;
}

// The title's legend for the slip surfaces, from a VTP's field data.
std::string slip_legend(vtkPolyData* lines) {
  auto value = [&](const char* name) {
    vtkDataArray* a = lines->GetFieldData()->GetArray(name);
    return a && a->GetNumberOfTuples() > 0 ? a->GetComponent(0, 0) : NAN;
  };
  return fmt::format("slip surfaces: red, accumulated plastic strain = {:g}; black, the dead zone's boundary "
                     "(moved {:.3g} mm)", value("slip_threshold"), 1e3 * value("dead_zone_displacement"));
}

// Decimals for "t = ... s" that tell consecutive frames apart.
int time_decimals(const std::vector<double>& times) {
  double step = INFINITY;
  for (size_t i = 1; i < times.size(); ++i)
    if (double d = std::abs(times[i] - times[i - 1]); d > 0) step = std::min(step, d);
  if (!std::isfinite(step)) return 3;
  return std::clamp(static_cast<int>(std::ceil(-std::log10(step) - 1e-9)), 2, 6);
}

// One run's frames as the first pass finds them: extent, field extremes, times, and the frames
// themselves when they are small enough to keep.
struct Series {
  Pvd pvd;
  std::vector<size_t> selected;  // pvd positions drawn
  std::vector<FrameData> cache;  // per selected frame, if caching
  bool caching = true;
  std::vector<double> times;     // per selected frame
  std::array<double, 4> bounds{1, -1, 1, -1};
  std::array<double, 2> z_bounds{1, -1};
  std::array<double, 2> material_along_clip{INFINITY, -INFINITY};  // --clip: the material's extent
  bool three_d = false;
  std::vector<double> max, min;  // per field
  std::optional<double> spacing;
  std::optional<double> inclination;  // the bed frame's, from the first frame

  FrameData frame(size_t n, const std::vector<std::string>& fields) {
    return caching ? std::move(cache[n]) : read_frame(pvd.frames[selected[n]].file, fields);
  }
};

void grow(std::array<double, 4>& bounds, const std::array<double, 4>& more) {
  if (!(more[0] <= more[1])) return;
  const bool first = !(bounds[0] <= bounds[1]);
  for (int k = 0; k < 4; k += 2) {
    bounds[k] = first ? more[k] : std::min(bounds[k], more[k]);
    bounds[k + 1] = first ? more[k + 1] : std::max(bounds[k + 1], more[k + 1]);
  }
}

// The first pass over `selected` frames of `pvd`, keeping the frames while they stay within `budget` bytes.
Series scan(Pvd pvd, std::vector<size_t> selected, const Options& opts, double budget) {
  Series s;
  s.pvd = std::move(pvd);
  s.selected = std::move(selected);
  s.max.assign(opts.fields.size(), 0.0);
  s.min.assign(opts.fields.size(), INFINITY);
  double cached = 0;
  for (size_t i : s.selected) {
    FrameData f = read_frame(s.pvd.frames[i].file, opts.fields);
    s.times.push_back(f.time.value_or(s.pvd.frames[i].timestep));
    if (f.bounds[0] <= f.bounds[1]) {
      const bool first = !(s.bounds[0] <= s.bounds[1]);
      grow(s.bounds, f.bounds);
      s.z_bounds[0] = first ? f.z_bounds[0] : std::min(s.z_bounds[0], f.z_bounds[0]);
      s.z_bounds[1] = first ? f.z_bounds[1] : std::max(s.z_bounds[1], f.z_bounds[1]);
    }
    s.three_d = s.three_d || f.is_3d();
    if (opts.clip && f.material->GetNumberOfPoints() > 0) {
      double b[6];
      f.material->GetBounds(b);
      const int a = axis_index(opts.clip->axis);
      s.material_along_clip = {std::min(s.material_along_clip[0], b[2 * a]),
                               std::max(s.material_along_clip[1], b[2 * a + 1])};
    }
    for (size_t k = 0; k < opts.fields.size(); ++k)
      if (f.material->GetNumberOfPoints() > 0) {
        s.max[k] = std::max(s.max[k], f.field_max[opts.fields[k]]);
        s.min[k] = std::min(s.min[k], f.field_min[opts.fields[k]]);
      }
    if (!s.spacing) s.spacing = infer_spacing(f);
    if (!s.inclination) s.inclination = f.inclination;
    cached += (f.material->GetNumberOfPoints() * (12.0 + 4.0 * opts.fields.size()) +
               f.boundary->GetNumberOfPoints() * 12.0);
    s.caching = s.caching && cached <= budget;
    if (s.caching) s.cache.push_back(std::move(f));
  }
  if (!s.caching) s.cache.clear();
  return s;
}

// The selected frame of `b` nearest in time to `t` (ties: the earlier).
size_t nearest(const Series& b, double t) {
  size_t best = 0;
  for (size_t n = 1; n < b.times.size(); ++n)
    if (std::abs(b.times[n] - t) < std::abs(b.times[best] - t)) best = n;
  return best;
}

// The initial column's outline: the first frame of the pvd (drawn or not).
vtkSmartPointer<vtkPolyData> initial_outline(const Series& s, double dx) {
  return material_outline(read_frame(s.pvd.frames.front().file, {}), dx);
}

}  // namespace

int run(const Options& opts) {
  validate(opts);
  const fs::path out_dir(opts.out_dir);
  auto say = [&](const std::string& line) {
    if (!opts.quiet) std::fprintf(stdout, "%s\n", line.c_str()), std::fflush(stdout);
  };
  const bool beside = !opts.beside.empty();
  auto every = [&](const Pvd& pvd) {
    std::vector<size_t> selected;
    for (size_t i = 0; i < pvd.frames.size(); i += static_cast<size_t>(opts.every)) selected.push_back(i);
    return selected;
  };

  // First pass: the runs' extent, each field's extremes and the times; frames kept if small.
  Pvd pvd_a = read_pvd(find_pvd(out_dir));
  std::vector<size_t> selected_a = every(pvd_a);
  Series a = scan(std::move(pvd_a), std::move(selected_a), opts, beside ? cache_bytes / 2 : cache_bytes);
  const Pvd& pvd = a.pvd;
  const fs::path other_dir(opts.beside);
  std::optional<Series> b;
  if (beside) {
    Pvd pvd_b = read_pvd(find_pvd(other_dir));
    std::vector<size_t> all_b(pvd_b.frames.size());
    for (size_t i = 0; i < all_b.size(); ++i) all_b[i] = i;  // matched by time, so every frame
    b = scan(std::move(pvd_b), std::move(all_b), opts, cache_bytes / 2);
  }
  std::array<double, 4> bounds = a.bounds;
  if (b) grow(bounds, b->bounds);
  const std::array<double, 2> z_bounds = a.z_bounds;
  const bool three_d = a.three_d || (b && b->three_d);
  std::vector<double> max = a.max, min = a.min;
  if (b)
    for (size_t k = 0; k < max.size(); ++k) max[k] = std::max(max[k], b->max[k]), min[k] = std::min(min[k], b->min[k]);
  const std::optional<double> spacing = a.spacing ? a.spacing : b ? b->spacing : std::nullopt;

  const double extent = std::max(bounds[1] - bounds[0], bounds[3] - bounds[2]);
  const double dx = spacing.value_or(extent > 0 ? extent / 100 : 0.01);
  // Discs of radius dx/sqrt(2) cover a square lattice of spacing dx: the mass reads as a continuum.
  const double radius = 0.72 * dx;

  std::vector<FieldStyle> styles;
  for (size_t k = 0; k < opts.fields.size(); ++k) {
    FieldStyle s = style_of(opts.fields[k]);
    s.log = opts.log && takes_log(s.array);
    const double top = max[k] > 0 ? max[k] : 1.0;  // an all-zero field still gets a valid range
    // Below 0 only when truly negative (a pressure of -1e-14 Pa is round-off of 0).
    const double bottom = !std::isfinite(min[k])      ? 0.0
                          : s.array == "density"      ? min[k]
                          : min[k] < -1e-6 * max[k]   ? min[k]
                                                      : 0.0;
    if (opts.range) {
      s.min = opts.range->first, s.max = opts.range->second;
    } else if (s.log) {
      s.min = top / 1000, s.max = top;
    } else {
      s.min = bottom, s.max = max[k] > bottom ? max[k] : bottom + (bottom != 0 ? 1e-3 * std::abs(bottom) : 1.0);
    }
    styles.push_back(s);
  }

  const std::string name_b = b ? other_dir.lexically_normal().filename().string() : std::string();
  for (const auto& [flag, asked] : {std::pair<const char*, bool>{"--slip", opts.slip}, {"--outline", opts.outline},
                                    {"--beside", beside}})
    if (asked && three_d)
      throw std::runtime_error(fmt::format("{}: {} is a 3D run; {} draws 2D runs only", flag,
                                           a.three_d ? pvd.case_name : b->pvd.case_name, flag));
  std::optional<Pvd> slip, slip_b;
  if (opts.slip) slip = slip_series(out_dir, pvd, opts.quiet);
  if (opts.slip && b) slip_b = slip_series(other_dir, b->pvd, opts.quiet);

  if (opts.clip) {
    const Clip& c = *opts.clip;
    if (!three_d)
      throw std::runtime_error(fmt::format(
          "--clip {}={:g}: {} is a 2D run (every particle at z = 0 and no field data dimension = 3); "
          "--clip cuts 3D runs only", c.axis, c.value, pvd.case_name));
    if (!(a.material_along_clip[0] <= c.value && c.value <= a.material_along_clip[1]))
      throw std::runtime_error(fmt::format(
          "--clip {}={:g}: the plane misses the material, which spans {} = {:.4g} .. {:.4g} m in the "
          "frames rendered", c.axis, c.value, c.axis, a.material_along_clip[0], a.material_along_clip[1]));
  }

  // 2D: the x-y plane (side by side: two panels of half the width). 3D: the oblique view, or the
  // cut's face square-on.
  const int panels = beside ? 2 : 1;
  std::optional<View2D> view;
  std::optional<View3D> view3;
  std::unique_ptr<Scene> scene_ptr;
  if (!three_d) {
    view = fit_view(bounds, radius, opts.width / panels, opts.height);
    scene_ptr = std::make_unique<Scene>(*view, radius, styles, panels);
  } else {
    view3 = view_3d({bounds[0], bounds[1], bounds[2], bounds[3], z_bounds[0], z_bounds[1]}, opts.clip, dx,
                    opts.width, opts.height);
    scene_ptr = std::make_unique<Scene>(*view3, dx, styles, opts.clip);
  }
  Scene& scene = *scene_ptr;
  const std::array<double, 4> scene_px = view ? view->scene_px : view3->scene_px;
  if (!three_d) {
    // The bed's frame: one for both panels when their beds' frames agree, else one each.
    auto angle = [](double deg) { return fmt::format("{:g}°", std::round(10 * deg) / 10); };
    if (b && a.inclination && b->inclination && *a.inclination != *b->inclination) {
      scene.set_bed_frame(*a.inclination, "left: bed frame, " + angle(*a.inclination), 0);
      scene.set_bed_frame(*b->inclination, "right: bed frame, " + angle(*b->inclination), 1);
    } else if (const auto th = a.inclination ? a.inclination : b ? b->inclination : std::nullopt) {
      scene.set_bed_frame(*th, "bed frame, " + angle(*th), panels - 1);
    }
    if (opts.outline) {
      scene.set_outline(initial_outline(a, a.spacing.value_or(dx)), 0);
      if (b) scene.set_outline(initial_outline(*b, b->spacing.value_or(dx)), 1);
    }
  }
  const std::string view_name =
      !three_d ? (beside ? "2D, side by side" : "2D")
      : opts.clip ? fmt::format("3D, cut at {} = {:g} m", opts.clip->axis, opts.clip->value)
                  : std::string("3D, oblique view");
  say(fmt::format("render {}{}: {} of {} frames ({}), {} particle spacing {:.4g} m, {}x{} ({})", pvd.case_name,
                  b ? " beside " + other_dir.string() : std::string(), a.selected.size(), pvd.frames.size(),
                  view_name, spacing ? "inferred" : "assumed", dx, opts.width, opts.height, scene.gl_version()));
  // A --clip view's pictures go beside the default view's: png/<field>_clip_z0.05/.
  std::string suffix = opts.clip ? "_" + clip_tag(*opts.clip) : std::string();
  if (beside) suffix += "_beside_" + name_b;
  if (opts.slip) suffix += "_slip";
  const std::string title_cut =
      opts.clip ? fmt::format("     cut at {} = {:g} m", opts.clip->axis, opts.clip->value) : std::string();
  const std::string title_name = b && b->pvd.case_name != pvd.case_name ? pvd.case_name + " | " + b->pvd.case_name
                                                                         : pvd.case_name;

  std::vector<fs::path> dirs;
  for (const auto& s : styles) {
    dirs.push_back(out_dir / "png" / (s.array + suffix));
    std::error_code ec;
    fs::create_directories(dirs.back(), ec);
    if (ec) throw std::runtime_error(fmt::format("{}: cannot make the folder ({})", dirs.back().string(), ec.message()));
  }

  // Second pass: draw and write.
  const int decimals = time_decimals(a.times);
  std::vector<std::vector<fs::path>> written(styles.size());
  const std::string name_a = out_dir.lexically_normal().filename().string();
  for (size_t n = 0; n < a.selected.size(); ++n) {
    const size_t i = a.selected[n];
    scene.set_frame(a.frame(n, opts.fields), 0);
    if (slip) {
      const auto lines = read_slip_vtp(slip->frames[i].file);
      scene.set_slip(lines, 0);
      scene.set_slip_legend(slip_legend(lines));
    }
    if (b) {
      // The other run's frame nearest in time; its own time named when it differs (a run that
      // came to rest earlier shows its last frame).
      const size_t m = nearest(*b, a.times[n]);
      FrameData other = b->caching ? b->cache[m] : read_frame(b->pvd.frames[b->selected[m]].file, opts.fields);
      scene.set_frame(other, 1);
      if (slip_b) scene.set_slip(read_slip_vtp(slip_b->frames[b->selected[m]].file), 1);
      const bool same_time = std::abs(b->times[m] - a.times[n]) <= 1e-9 * std::max(1.0, std::abs(a.times[n]));
      scene.set_panel_label(name_a.empty() ? pvd.case_name : name_a, 0);
      scene.set_panel_label(same_time ? name_b : fmt::format("{}  (t = {:.{}f} s)", name_b, b->times[m], decimals), 1);
    }
    for (size_t k = 0; k < styles.size(); ++k) {
      const std::string title = fmt::format("{}     {}{}     t = {:.{}f} s", title_name, styles[k].name,
                                            title_cut, a.times[n], decimals);
      vtkImageData* image = scene.render(k, title);
      if (n == 0) {
        const std::string problem = blank_frame_problem(image_stats(image, scene_px, background_rgb));
        if (!problem.empty())
          throw std::runtime_error(fmt::format("{}: first frame renders blank ({}): {}",
                                               pvd.frames[i].file.string(), styles[k].array, problem));
      }
      const fs::path png = dirs[k] / fmt::format("{}_{}{}_{:06d}.png", pvd.case_name, styles[k].array, suffix, i);
      write_png(image, png, png_compression);
      written[k].push_back(png);
    }
  }
  for (size_t k = 0; k < styles.size(); ++k)
    say(fmt::format("wrote {} PNGs to {} (colour range {:.4g} .. {:.4g}{})", written[k].size(),
                    dirs[k].string(), styles[k].min, styles[k].max, styles[k].log ? ", log" : ""));

  if (opts.mp4) {
    if (!ffmpeg_on_path()) {
      // Said even with quiet: the user asked for something that was not done.
      std::fprintf(stderr, "--mp4: ffmpeg is not on PATH, so no mp4 was made (the PNGs are complete)\n");
    } else {
      for (size_t k = 0; k < styles.size(); ++k) {
        const fs::path mp4 = out_dir / "png" / fmt::format("{}_{}{}.mp4", pvd.case_name, styles[k].array, suffix);
        write_mp4(written[k], mp4, mp4_fps);
        say(fmt::format("wrote {}", mp4.string()));
      }
    }
  }
  return 0;
}

}  // namespace gransph::render
