// gransph::render::run — a run's pvd in, one PNG sequence per field out.
#include "gransph/render/render.hpp"

#include "ffmpeg.hpp"
#include "frame_data.hpp"
#include "image_check.hpp"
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

FieldStyle style_of(const std::string& field) {
  if (field == "plastic_strain")
    return {field, "plastic strain", "accumulated plastic strain [-]", ColourMap::viridis, 0, 1, false};
  if (field == "speed") return {field, "speed", "speed [m/s]", ColourMap::plasma, 0, 1, false};
  throw std::runtime_error(fmt::format("unknown field '{}' (expected plastic_strain or speed)", field));
}

void validate(const Options& o) {
  if (o.out_dir.empty()) throw std::runtime_error("no output folder given");
  if (o.fields.empty()) throw std::runtime_error("no field asked (expected plastic_strain and/or speed)");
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

}  // namespace

int run(const Options& opts) {
  validate(opts);
  const fs::path out_dir(opts.out_dir);
  const Pvd pvd = read_pvd(find_pvd(out_dir));
  auto say = [&](const std::string& line) {
    if (!opts.quiet) std::fprintf(stdout, "%s\n", line.c_str()), std::fflush(stdout);
  };

  std::vector<size_t> selected;
  for (size_t i = 0; i < pvd.frames.size(); i += static_cast<size_t>(opts.every)) selected.push_back(i);

  // First pass: the run's extent, each field's maximum and the times; frames kept if small.
  std::vector<FrameData> cache;
  std::vector<double> times;
  std::array<double, 4> bounds{1, -1, 1, -1};
  std::array<double, 2> z_bounds{1, -1};
  std::array<double, 2> material_along_clip{INFINITY, -INFINITY};  // --clip: the material's extent
  bool three_d = false;
  std::vector<double> max(opts.fields.size(), 0.0);
  std::optional<double> spacing;
  double cached = 0;
  bool caching = true;
  for (size_t i : selected) {
    FrameData f = read_frame(pvd.frames[i].file, opts.fields);
    times.push_back(f.time.value_or(pvd.frames[i].timestep));
    if (f.bounds[0] <= f.bounds[1]) {
      const bool first = !(bounds[0] <= bounds[1]);
      for (int k = 0; k < 4; k += 2) {
        bounds[k] = first ? f.bounds[k] : std::min(bounds[k], f.bounds[k]);
        bounds[k + 1] = first ? f.bounds[k + 1] : std::max(bounds[k + 1], f.bounds[k + 1]);
      }
      z_bounds[0] = first ? f.z_bounds[0] : std::min(z_bounds[0], f.z_bounds[0]);
      z_bounds[1] = first ? f.z_bounds[1] : std::max(z_bounds[1], f.z_bounds[1]);
    }
    three_d = three_d || f.is_3d();
    if (opts.clip && f.material->GetNumberOfPoints() > 0) {
      double b[6];
      f.material->GetBounds(b);
      const int a = axis_index(opts.clip->axis);
      material_along_clip = {std::min(material_along_clip[0], b[2 * a]), std::max(material_along_clip[1], b[2 * a + 1])};
    }
    for (size_t k = 0; k < opts.fields.size(); ++k) max[k] = std::max(max[k], f.field_max[opts.fields[k]]);
    if (!spacing) spacing = infer_spacing(f);
    cached += (f.material->GetNumberOfPoints() * (12.0 + 4.0 * opts.fields.size()) +
               f.boundary->GetNumberOfPoints() * 12.0);
    caching = caching && cached <= cache_bytes;
    if (caching) cache.push_back(std::move(f));
  }
  if (!caching) cache.clear();

  const double extent = std::max(bounds[1] - bounds[0], bounds[3] - bounds[2]);
  const double dx = spacing.value_or(extent > 0 ? extent / 100 : 0.01);
  // Discs of radius dx/sqrt(2) cover a square lattice of spacing dx: the mass reads as a continuum.
  const double radius = 0.72 * dx;

  std::vector<FieldStyle> styles;
  for (size_t k = 0; k < opts.fields.size(); ++k) {
    FieldStyle s = style_of(opts.fields[k]);
    s.log = opts.log && s.array == "plastic_strain";
    const double top = max[k] > 0 ? max[k] : 1.0;  // an all-zero field still gets a valid range
    if (opts.range) {
      s.min = opts.range->first, s.max = opts.range->second;
    } else {
      s.min = s.log ? top / 1000 : 0.0, s.max = top;
    }
    styles.push_back(s);
  }

  if (opts.slip && three_d)
    throw std::runtime_error(fmt::format("--slip: {} is a 3D run; slip surfaces are extracted from 2D runs only",
                                         pvd.case_name));
  std::optional<Pvd> slip;
  if (opts.slip) slip = slip_series(out_dir, pvd, opts.quiet);

  if (opts.clip) {
    const Clip& c = *opts.clip;
    if (!three_d)
      throw std::runtime_error(fmt::format(
          "--clip {}={:g}: {} is a 2D run (every particle at z = 0 and no field data dimension = 3); "
          "--clip cuts 3D runs only", c.axis, c.value, pvd.case_name));
    if (!(material_along_clip[0] <= c.value && c.value <= material_along_clip[1]))
      throw std::runtime_error(fmt::format(
          "--clip {}={:g}: the plane misses the material, which spans {} = {:.4g} .. {:.4g} m in the "
          "frames rendered", c.axis, c.value, c.axis, material_along_clip[0], material_along_clip[1]));
  }

  // 2D: the x-y plane. 3D: the oblique view, or the cut's face square-on.
  std::optional<View2D> view;
  std::optional<View3D> view3;
  std::unique_ptr<Scene> scene_ptr;
  if (!three_d) {
    view = fit_view(bounds, radius, opts.width, opts.height);
    scene_ptr = std::make_unique<Scene>(*view, radius, styles);
  } else {
    view3 = view_3d({bounds[0], bounds[1], bounds[2], bounds[3], z_bounds[0], z_bounds[1]}, opts.clip, dx,
                    opts.width, opts.height);
    scene_ptr = std::make_unique<Scene>(*view3, dx, styles, opts.clip);
  }
  Scene& scene = *scene_ptr;
  const std::array<double, 4> scene_px = view ? view->scene_px : view3->scene_px;
  const std::string view_name =
      !three_d ? "2D" : opts.clip ? fmt::format("3D, cut at {} = {:g} m", opts.clip->axis, opts.clip->value)
                                  : std::string("3D, oblique view");
  say(fmt::format("render {}: {} of {} frames ({}), {} particle spacing {:.4g} m, {}x{} ({})", pvd.case_name,
                  selected.size(), pvd.frames.size(), view_name, spacing ? "inferred" : "assumed", dx,
                  opts.width, opts.height, scene.gl_version()));
  // A --clip view's pictures go beside the default view's: png/<field>_clip_z0.05/.
  const std::string suffix = opts.clip ? "_" + clip_tag(*opts.clip) : opts.slip ? std::string("_slip") : std::string();
  const std::string title_cut =
      opts.clip ? fmt::format("     cut at {} = {:g} m", opts.clip->axis, opts.clip->value) : std::string();

  std::vector<fs::path> dirs;
  for (const auto& s : styles) {
    dirs.push_back(out_dir / "png" / (s.array + suffix));
    std::error_code ec;
    fs::create_directories(dirs.back(), ec);
    if (ec) throw std::runtime_error(fmt::format("{}: cannot make the folder ({})", dirs.back().string(), ec.message()));
  }

  // Second pass: draw and write.
  const int decimals = time_decimals(times);
  std::vector<std::vector<fs::path>> written(styles.size());
  for (size_t n = 0; n < selected.size(); ++n) {
    const size_t i = selected[n];
    const FrameData frame = caching ? std::move(cache[n]) : read_frame(pvd.frames[i].file, opts.fields);
    scene.set_frame(frame);
    if (slip) {
      const auto lines = read_slip_vtp(slip->frames[i].file);
      scene.set_slip(lines);
      scene.set_slip_legend(slip_legend(lines));
    }
    for (size_t k = 0; k < styles.size(); ++k) {
      const std::string title = fmt::format("{}     {}{}     t = {:.{}f} s", pvd.case_name, styles[k].name,
                                            title_cut, times[n], decimals);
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
