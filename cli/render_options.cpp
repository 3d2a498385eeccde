// The render command-line flags (CLI11), validated as they are parsed; the fields from the
// renderer's table (gransph/render/fields.hpp).
#include "options.hpp"

#include "gransph/render/fields.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace gransph::cli {
namespace {

// Whole-string number parse; nullopt on anything else.
std::optional<double> parse_double(const std::string& s) {
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (*end != '\0' || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<int> parse_int(const std::string& s) {
  if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos || s.size() > 6)
    return std::nullopt;
  return std::atoi(s.c_str());
}

// --field, from the renderer's table of fields.
void add_field_option(CLI::App& cmd, render::Options& opts) {
  std::vector<std::string> all_fields;
  std::string help;
  const auto& table = render::fields();
  for (size_t k = 0; k < table.size(); ++k) {
    all_fields.push_back(table[k].array);
    help += (k == 0 ? "" : k + 1 == table.size() ? " or " : ", ") + std::string(table[k].help);
  }
  std::vector<std::string> choices = all_fields;
  choices.push_back("all");
  cmd.add_option_function<std::vector<std::string>>(
         "--field",
         [&opts, all_fields](const std::vector<std::string>& asked) {
           opts.fields.clear();
           for (const auto& f : asked) {
             const auto add = f == "all" ? all_fields : std::vector<std::string>{f};
             for (const auto& a : add)
               if (std::find(opts.fields.begin(), opts.fields.end(), a) == opts.fields.end())
                 opts.fields.push_back(a);
           }
         },
         "Field(s) to colour by: " + help + ", or all (default plastic_strain and speed; repeatable)")
      ->check(CLI::IsMember(choices))
      ->type_name("FIELD");
}

// --size WxH and --range MIN:MAX.
void add_size_and_range(CLI::App& cmd, render::Options& opts) {
  cmd.add_option_function<std::string>(
         "--size",
         [&opts](const std::string& s) {
           const auto x = s.find_first_of("xX");
           const auto w = x == std::string::npos ? std::nullopt : parse_int(s.substr(0, x));
           const auto h = x == std::string::npos ? std::nullopt : parse_int(s.substr(x + 1));
           if (!w || !h)
             throw CLI::ValidationError("--size", "expected WIDTHxHEIGHT in pixels, e.g. 1280x720, got '" + s + "'");
           if (*w < 64 || *h < 64 || *w > 8192 || *h > 8192)
             throw CLI::ValidationError("--size", fmt::format("{}x{} is outside 64x64 .. 8192x8192", *w, *h));
           opts.width = *w;
           opts.height = *h;
         },
         fmt::format("Picture size in pixels (default {}x{})", opts.width, opts.height))
      ->type_name("WxH");

  cmd.add_option_function<std::string>(
         "--range",
         [&opts](const std::string& s) {
           const auto colon = s.find(':');
           const auto lo = colon == std::string::npos ? std::nullopt : parse_double(s.substr(0, colon));
           const auto hi = colon == std::string::npos ? std::nullopt : parse_double(s.substr(colon + 1));
           if (!lo || !hi)
             throw CLI::ValidationError("--range", "expected MIN:MAX (two numbers), e.g. 0:2.5, got '" + s + "'");
           if (!(*lo < *hi))
             throw CLI::ValidationError("--range", fmt::format("MIN must be below MAX, got {}:{}", *lo, *hi));
           opts.range = std::make_pair(*lo, *hi);
         },
         "Fixed colour range for every field asked (default 0 to the sequence's maximum)")
      ->type_name("MIN:MAX");

}

// --clip AXIS=VALUE.
void add_clip_option(CLI::App& cmd, render::Options& opts) {
  cmd.add_option_function<std::string>(
         "--clip",
         [&opts](const std::string& s) {
           const auto eq = s.find('=');
           const std::string axis = eq == std::string::npos ? s : s.substr(0, eq);
           const auto value = eq == std::string::npos ? std::nullopt : parse_double(s.substr(eq + 1));
           if (axis != "x" && axis != "y" && axis != "z")
             throw CLI::ValidationError(
                 "--clip", "expected AXIS=VALUE with AXIS x, y or z and VALUE a position in metres, "
                           "e.g. z=0.05; got '" + s + "' (axis '" + axis + "' is not x, y or z)");
           if (!value)
             throw CLI::ValidationError(
                 "--clip", "expected AXIS=VALUE with AXIS x, y or z and VALUE a position in metres, "
                           "e.g. z=0.05; got '" + s + "' (VALUE is not a number)");
           opts.clip = render::Clip{axis[0], *value};
         },
         "3D runs: keep the material at AXIS <= VALUE [m] (AXIS x, y or z) and view the cut face square-on")
      ->type_name("AXIS=VALUE");
}

// --map (the hazard maps, from the renderer's table) and --dem; the frames' flags do not go with them.
void add_map_options(CLI::App& cmd, render::Options& opts) {
  std::vector<std::string> all_maps, choices;
  std::string help;
  const auto& table = render::hazard_maps();
  for (size_t k = 0; k < table.size(); ++k) {
    all_maps.push_back(table[k].name);
    help += (k == 0 ? "" : k + 1 == table.size() ? " or " : ", ") + std::string(table[k].help);
  }
  choices = all_maps;
  choices.push_back("all");
  CLI::Option* map = cmd.add_option_function<std::vector<std::string>>(
                            "--map",
                            [&opts, all_maps](const std::vector<std::string>& asked) {
                              for (const auto& m : asked)
                                for (const auto& a : m == "all" ? all_maps : std::vector<std::string>{m})
                                  if (std::find(opts.maps.begin(), opts.maps.end(), a) == opts.maps.end())
                                    opts.maps.push_back(a);
                            },
                            "3D runs on a DEM: draw the hazard map OUTDIR/maps/MAP.tif over the DEM's hillshade "
                            "(into OUTDIR/png/maps/<case>_MAP.png) instead of the frames: " + help +
                                ", or all (repeatable)")
                        ->check(CLI::IsMember(choices))
                        ->type_name("MAP");
  for (const char* frames_only : {"--field", "--log", "--every", "--clip", "--slip", "--outline", "--beside", "--mp4"})
    map->excludes(frames_only);
  cmd.add_option("--dem", opts.dem, "With --map: the DEM the run stood on (default run.json's georeferencing.dem_file)")
      ->check(CLI::ExistingFile)
      ->needs(map)
      ->type_name("FILE");
}

}  // namespace

void add_render_options(CLI::App& cmd, render::Options& opts) {
  cmd.add_option("OUTDIR", opts.out_dir, "A run's output folder (holds <case>.pvd and frames/)")
      ->required()
      ->check(CLI::ExistingDirectory);
  add_field_option(cmd, opts);
  add_size_and_range(cmd, opts);
  cmd.add_flag("--log", opts.log,
               "Log colour scale for plastic strain and eta (lower end: --range MIN, else max/1000)");

  cmd.add_option("--every", opts.every, "Render every N-th frame of the pvd (default 1)")
      ->check(CLI::PositiveNumber)
      ->type_name("N");

  add_clip_option(cmd, opts);

  cmd.add_flag("--slip", opts.slip,
               "2D runs: draw the slip surfaces (OUTDIR/<case>_slip.pvd, extracted first if absent) over the particles: "
               "the plastic-strain iso-line in red, the dead zone's boundary in black");

  cmd.add_flag("--outline", opts.outline,
               "2D runs: draw the initial column's outline (the first frame's free surface), dashed, over every frame");

  cmd.add_option("--beside", opts.beside,
                 "2D runs: draw a second run's folder to the right, frame by frame at the nearest time, at one scale "
                 "and under one colour bar (into OUTDIR/png/<field>_beside_<OUTDIR2's name>/; --size is the whole picture)")
      ->check(CLI::ExistingDirectory)
      ->type_name("OUTDIR2");

  cmd.add_flag("--mp4", opts.mp4,
               "Also join each field's PNGs into OUTDIR/png/<case>_<field>.mp4 (needs ffmpeg on PATH)");

  add_map_options(cmd, opts);
}

}  // namespace gransph::cli
