// gransph::render::run — a run's pvd in, one PNG sequence per field out.
#include "gransph/render/render.hpp"

#include "analysis/slip/slip.hpp"
#include "ffmpeg.hpp"
#include "gransph/render/fields.hpp"
#include "image_check.hpp"
#include "map_picture.hpp"
#include "outline.hpp"
#include "png_file.hpp"
#include "scene.hpp"
#include "series.hpp"
#include "slip_lines.hpp"

#include <vtkImageData.h>
#include <vtkPolyData.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <stdexcept>

namespace fs = std::filesystem;

namespace gransph::render {
namespace {

using analysis::Pvd;

constexpr int png_compression = 4;   // zlib level: near level 6's size, much faster
constexpr int mp4_fps = 10;
constexpr double cache_bytes = 128e6;  // keep the first pass's frames in memory up to this

void validate(const Options& o) {
  if (o.out_dir.empty()) throw std::runtime_error("no output folder given");
  if (o.fields.empty()) throw std::runtime_error(fmt::format("no field asked (expected {})", field_names()));
  for (const auto& f : o.fields) field(f);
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
    analysis::SlipOptions so;
    so.out_dir = out_dir.string();
    so.quiet = quiet;
    analysis::extract_slip_surfaces(so);
  }
  Pvd slip = analysis::read_pvd(file);
  if (slip.frames.size() != pvd.frames.size())
    throw std::runtime_error(fmt::format("{}: lists {} frames, {} lists {}: stale; run `gransph slip {}` again",
                                         file.string(), slip.frames.size(), pvd.path.string(), pvd.frames.size(),
                                         out_dir.string()));
  return slip;
}

// The runs drawn (OUTDIR's, and --beside's) after the first pass, and what their pictures share.
struct Runs {
  FrameSeries a;
  std::optional<FrameSeries> b;
  fs::path out_dir, other_dir;
  std::string name_a, name_b;  // the folders' names (panel labels)
  std::array<double, 4> bounds{};
  bool three_d = false;
  std::vector<double> max, min;  // per field, over both runs
  std::optional<double> spacing;
  double dx = 0;  // the spacing, inferred or assumed
  std::optional<Pvd> slip, slip_b;  // --slip: the runs' slip surfaces
};

Runs scan_runs(const Options& opts) {
  Runs r;
  r.out_dir = opts.out_dir;
  r.other_dir = opts.beside;
  const bool beside = !opts.beside.empty();
  Pvd pvd_a = analysis::read_pvd(analysis::find_pvd(r.out_dir));
  std::vector<size_t> selected;
  for (size_t i = 0; i < pvd_a.frames.size(); i += static_cast<size_t>(opts.every)) selected.push_back(i);
  r.a = scan(std::move(pvd_a), std::move(selected), opts, beside ? cache_bytes / 2 : cache_bytes);
  if (beside) {
    Pvd pvd_b = analysis::read_pvd(analysis::find_pvd(r.other_dir));
    std::vector<size_t> all_b(pvd_b.frames.size());
    for (size_t i = 0; i < all_b.size(); ++i) all_b[i] = i;  // matched by time, so every frame
    r.b = scan(std::move(pvd_b), std::move(all_b), opts, cache_bytes / 2);
  }
  r.bounds = r.a.bounds;
  if (r.b) grow(r.bounds, r.b->bounds);
  r.three_d = r.a.three_d || (r.b && r.b->three_d);
  r.max = r.a.max, r.min = r.a.min;
  if (r.b)
    for (size_t k = 0; k < r.max.size(); ++k)
      r.max[k] = std::max(r.max[k], r.b->max[k]), r.min[k] = std::min(r.min[k], r.b->min[k]);
  r.spacing = r.a.spacing ? r.a.spacing : r.b ? r.b->spacing : std::nullopt;
  const double extent = std::max(r.bounds[1] - r.bounds[0], r.bounds[3] - r.bounds[2]);
  r.dx = r.spacing.value_or(extent > 0 ? extent / 100 : 0.01);
  r.name_a = r.out_dir.lexically_normal().filename().string();
  if (r.b) r.name_b = r.other_dir.lexically_normal().filename().string();
  return r;
}

// One colour range per field for the whole sequence (fields.hpp says where each starts).
std::vector<FieldStyle> colour_ranges(const Options& opts, const Runs& r) {
  std::vector<FieldStyle> styles;
  for (size_t k = 0; k < opts.fields.size(); ++k) {
    const Field& f = field(opts.fields[k]);
    FieldStyle s{f.array, f.name, f.bar_title, f.map, 0, 1, opts.log && f.takes_log};
    const double max = r.max[k], min = r.min[k];
    const double top = max > 0 ? max : 1.0;  // an all-zero field still gets a valid range
    // Below 0 only when truly negative (a pressure of -1e-14 Pa is round-off of 0).
    const double bottom = !std::isfinite(min) ? 0.0 : f.from_minimum ? min : min < -1e-6 * max ? min : 0.0;
    if (opts.range) {
      s.min = opts.range->first, s.max = opts.range->second;
    } else if (s.log) {
      s.min = top / 1000, s.max = top;
    } else {
      s.min = bottom, s.max = max > bottom ? max : bottom + (bottom != 0 ? 1e-3 * std::abs(bottom) : 1.0);
    }
    styles.push_back(s);
  }
  return styles;
}

// The views asked of these runs: the 2D-only ones of a 3D run, and a cut that misses the material, are errors.
void check_views(const Options& opts, const Runs& r) {
  const std::string& name = r.a.three_d ? r.a.pvd.case_name : r.b ? r.b->pvd.case_name : r.a.pvd.case_name;
  for (const auto& [flag, asked] : {std::pair<const char*, bool>{"--slip", opts.slip}, {"--outline", opts.outline},
                                    {"--beside", r.b.has_value()}})
    if (asked && r.three_d)
      throw std::runtime_error(fmt::format("{}: {} is a 3D run; {} draws 2D runs only", flag, name, flag));
  if (!opts.clip) return;
  const Clip& c = *opts.clip;
  if (!r.three_d)
    throw std::runtime_error(fmt::format(
        "--clip {}={:g}: {} is a 2D run (every particle at z = 0 and no field data dimension = 3); "
        "--clip cuts 3D runs only", c.axis, c.value, r.a.pvd.case_name));
  if (!(r.a.material_along_clip[0] <= c.value && c.value <= r.a.material_along_clip[1]))
    throw std::runtime_error(fmt::format(
        "--clip {}={:g}: the plane misses the material, which spans {} = {:.4g} .. {:.4g} m in the "
        "frames rendered", c.axis, c.value, c.axis, r.a.material_along_clip[0], r.a.material_along_clip[1]));
}

// 2D: the x-y plane (side by side: two panels of half the width), with the bed's frame and the
// outline. 3D: the oblique view, or the cut's face square-on. `scene_px` gets the scene area.
std::unique_ptr<Scene> make_scene(const Options& opts, const Runs& r, const std::vector<FieldStyle>& styles,
                                  std::array<double, 4>& scene_px) {
  if (r.three_d) {
    const View3D v = view_3d({r.bounds[0], r.bounds[1], r.bounds[2], r.bounds[3], r.a.z_bounds[0], r.a.z_bounds[1]},
                             opts.clip, r.dx, opts.width, opts.height);
    scene_px = v.scene_px;
    return std::make_unique<Scene>(v, r.dx, styles, opts.clip);
  }
  // Discs of radius dx/sqrt(2) cover a square lattice of spacing dx: the mass reads as a continuum.
  const double radius = 0.72 * r.dx;
  const int panels = r.b ? 2 : 1;
  const View2D v = fit_view(r.bounds, radius, opts.width / panels, opts.height);
  scene_px = v.scene_px;
  auto scene = std::make_unique<Scene>(v, radius, styles, panels);
  // The bed's frame: one for both panels when their beds' frames agree, else one each.
  auto angle = [](double deg) { return fmt::format("{:g}°", std::round(10 * deg) / 10); };
  const auto& ia = r.a.inclination;
  if (r.b && ia && r.b->inclination && *ia != *r.b->inclination) {
    scene->set_bed_frame(*ia, "left: bed frame, " + angle(*ia), 0);
    scene->set_bed_frame(*r.b->inclination, "right: bed frame, " + angle(*r.b->inclination), 1);
  } else if (const auto th = ia ? ia : r.b ? r.b->inclination : std::nullopt) {
    scene->set_bed_frame(*th, "bed frame, " + angle(*th), panels - 1);
  }
  if (opts.outline) {  // the initial column's outline: the first frame of the pvd (drawn or not)
    auto outline = [&](const FrameSeries& s) {
      return material_outline(read_draw_data(s.pvd.frames.front().file, {}), s.spacing.value_or(r.dx));
    };
    scene->set_outline(outline(r.a), 0);
    if (r.b) scene->set_outline(outline(*r.b), 1);
  }
  return scene;
}

// What the pictures' folders and files are called after the field: png/<field><suffix>/.
std::string picture_suffix(const Options& opts, const Runs& r) {
  // A --clip view's pictures go beside the default view's: png/<field>_clip_z0.05/.
  std::string suffix = opts.clip ? "_" + clip_tag(*opts.clip) : std::string();
  if (r.b) suffix += "_beside_" + r.name_b;
  if (opts.slip) suffix += "_slip";
  return suffix;
}

struct Pictures {
  std::vector<fs::path> dirs;                 // per field
  std::vector<std::vector<fs::path>> written;  // per field
  std::string suffix;
};

// The second pass: every selected frame drawn in every field and written.
void draw_frames(const Options& opts, Runs& r, Scene& scene, const std::vector<FieldStyle>& styles,
                 const std::array<double, 4>& scene_px, Pictures& out) {
  const std::optional<Pvd>&slip = r.slip, &slip_b = r.slip_b;
  const Pvd& pvd = r.a.pvd;
  const std::string title_cut =
      opts.clip ? fmt::format("     cut at {} = {:g} m", opts.clip->axis, opts.clip->value) : std::string();
  const std::string title_name =
      r.b && r.b->pvd.case_name != pvd.case_name ? pvd.case_name + " | " + r.b->pvd.case_name : pvd.case_name;
  const int decimals = time_decimals(r.a.times);
  for (size_t n = 0; n < r.a.selected.size(); ++n) {
    const size_t i = r.a.selected[n];
    scene.set_frame(r.a.take(n, opts.fields), 0);
    if (slip) {
      const auto lines = read_slip_vtp(slip->frames[i].file);
      scene.set_slip(lines, 0);
      scene.set_slip_legend(slip_legend(lines));
    }
    if (r.b) {
      // The other run's frame nearest in time; its own time named when it differs (a run that
      // came to rest earlier shows its last frame).
      const size_t m = r.b->nearest(r.a.times[n]);
      scene.set_frame(r.b->copy(m, opts.fields), 1);
      if (slip_b) scene.set_slip(read_slip_vtp(slip_b->frames[r.b->selected[m]].file), 1);
      const double tb = r.b->times[m], ta = r.a.times[n];
      const bool same_time = std::abs(tb - ta) <= 1e-9 * std::max(1.0, std::abs(ta));
      scene.set_panel_label(r.name_a.empty() ? pvd.case_name : r.name_a, 0);
      scene.set_panel_label(same_time ? r.name_b : fmt::format("{}  (t = {:.{}f} s)", r.name_b, tb, decimals), 1);
    }
    for (size_t k = 0; k < styles.size(); ++k) {
      const std::string title = fmt::format("{}     {}{}     t = {:.{}f} s", title_name, styles[k].name,
                                            title_cut, r.a.times[n], decimals);
      vtkImageData* image = scene.render(k, title);
      if (n == 0) {
        const std::string problem = blank_frame_problem(image_stats(image, scene_px, background_rgb));
        if (!problem.empty())
          throw std::runtime_error(fmt::format("{}: first frame renders blank ({}): {}",
                                               pvd.frames[i].file.string(), styles[k].array, problem));
      }
      const fs::path png =
          out.dirs[k] / fmt::format("{}_{}{}_{:06d}.png", pvd.case_name, styles[k].array, out.suffix, i);
      write_png(image, png, png_compression);
      out.written[k].push_back(png);
    }
  }
}

void write_mp4s(const Runs& r, const std::vector<FieldStyle>& styles, const Pictures& pictures,
                const std::function<void(const std::string&)>& say) {
  if (!ffmpeg_on_path()) {
    // Said even with quiet: the user asked for something that was not done.
    std::fprintf(stderr, "--mp4: ffmpeg is not on PATH, so no mp4 was made (the PNGs are complete)\n");
    return;
  }
  for (size_t k = 0; k < styles.size(); ++k) {
    const fs::path mp4 =
        r.out_dir / "png" / fmt::format("{}_{}{}.mp4", r.a.pvd.case_name, styles[k].array, pictures.suffix);
    write_mp4(pictures.written[k], mp4, mp4_fps);
    say(fmt::format("wrote {}", mp4.string()));
  }
}

// --map: the hazard maps only; the frames' options do not apply.
int run_maps(const Options& o) {
  for (const auto& m : o.maps) hazard_map(m);
  if (o.width < 64 || o.height < 64 || o.width > 8192 || o.height > 8192)
    throw std::runtime_error(fmt::format("picture size {}x{} is outside 64x64 .. 8192x8192", o.width, o.height));
  if (o.range && !(o.range->first < o.range->second))
    throw std::runtime_error(fmt::format("--range {}:{}: MIN must be below MAX", o.range->first, o.range->second));
  for (const auto& [flag, asked] : {std::pair<const char*, bool>{"--slip", o.slip}, {"--outline", o.outline},
                                    {"--beside", !o.beside.empty()}, {"--clip", o.clip.has_value()},
                                    {"--mp4", o.mp4}, {"--log", o.log}, {"--every", o.every != 1}})
    if (asked)
      throw std::runtime_error(fmt::format("{} is for the frames' pictures, --map draws the hazard maps: "
                                           "render them apart", flag));
  render_maps(o);
  return 0;
}

}  // namespace

int run(const Options& opts) {
  if (!opts.maps.empty()) return run_maps(opts);
  validate(opts);
  const std::function<void(const std::string&)> say = [&](const std::string& line) {
    if (!opts.quiet) std::fprintf(stdout, "%s\n", line.c_str()), std::fflush(stdout);
  };
  // First pass: the runs' extent, each field's extremes and the times; frames kept if small.
  Runs r = scan_runs(opts);
  const std::vector<FieldStyle> styles = colour_ranges(opts, r);
  check_views(opts, r);
  if (opts.slip) r.slip = slip_series(r.out_dir, r.a.pvd, opts.quiet);
  if (opts.slip && r.b) r.slip_b = slip_series(r.other_dir, r.b->pvd, opts.quiet);
  std::array<double, 4> scene_px{};
  const std::unique_ptr<Scene> scene = make_scene(opts, r, styles, scene_px);
  const std::string view_name =
      !r.three_d ? (r.b ? "2D, side by side" : "2D")
      : opts.clip ? fmt::format("3D, cut at {} = {:g} m", opts.clip->axis, opts.clip->value)
                  : std::string("3D, oblique view");
  say(fmt::format("render {}{}: {} of {} frames ({}), {} particle spacing {:.4g} m, {}x{} ({})", r.a.pvd.case_name,
                  r.b ? " beside " + r.other_dir.string() : std::string(), r.a.selected.size(),
                  r.a.pvd.frames.size(), view_name, r.spacing ? "inferred" : "assumed", r.dx, opts.width,
                  opts.height, scene->gl_version()));

  Pictures pictures;
  pictures.suffix = picture_suffix(opts, r);
  pictures.written.resize(styles.size());
  for (const auto& s : styles) {
    pictures.dirs.push_back(r.out_dir / "png" / (s.array + pictures.suffix));
    std::error_code ec;
    fs::create_directories(pictures.dirs.back(), ec);
    if (ec)
      throw std::runtime_error(fmt::format("{}: cannot make the folder ({})", pictures.dirs.back().string(), ec.message()));
  }
  // Second pass: draw and write.
  draw_frames(opts, r, *scene, styles, scene_px, pictures);
  for (size_t k = 0; k < styles.size(); ++k)
    say(fmt::format("wrote {} PNGs to {} (colour range {:.4g} .. {:.4g}{})", pictures.written[k].size(),
                    pictures.dirs[k].string(), styles[k].min, styles[k].max, styles[k].log ? ", log" : ""));
  if (opts.mp4) write_mp4s(r, styles, pictures, say);
  return 0;
}

}  // namespace gransph::render
