// `gransph render --map`: a run's hazard maps over its DEM's hillshade (map_picture.hpp).
#include "map_picture.hpp"

#include "image_check.hpp"
#include "png_file.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace fs = std::filesystem;

namespace gransph::render {
namespace {

constexpr int png_compression = 4;  // as the frames' pictures

// "t = 240 s": the deposit's time; the largest values and the arrivals are over the run up to it.
std::string map_title(const MapInput& in, const HazardMap& m) {
  const std::string when = std::string(m.name) == "deposit_depth" ? fmt::format("at t = {:g} s", in.time)
                                                                    : fmt::format("over t = 0 .. {:g} s", in.time);
  return fmt::format("{}     {} {}", in.case_name, m.title, when);
}

std::string map_caption(const MapInput& in) {
  return fmt::format("over the hillshade of {} (sun at azimuth 315°, altitude 45°); release outlined in blue; north up{}",
                     in.dem_file.filename().string(), in.crs_name.empty() ? "" : ", " + in.crs_name);
}

}  // namespace

MapDrawing draw_map(const MapInput& in, const HazardMap& m, const std::optional<std::pair<double, double>>& range,
                    int width, int height) {
  const auto [min, max] = range ? *range : map_range(in.map, m);
  const MapCells cells = map_cells(in, m, min, max);
  MapDrawing d;
  const auto& g = in.map.geotransform;
  d.west = g[0], d.south = g[3] + in.map.rows * g[5];
  const double east_m = in.map.columns * in.map.cell_x(), north_m = in.map.rows * in.map.cell_y();
  d.view = fit_view({0, east_m, 0, north_m}, 0.0, width, height);
  const FieldStyle style{m.name, m.title, m.bar_title, m.map, min, max, false};
  Scene scene(d.view, std::min(in.map.cell_x(), in.map.cell_y()), {style});
  scene.set_map_image(cells.rgb, in.map.cell_x(), in.map.cell_y());
  std::vector<std::array<double, 2>> release;
  for (const auto& p : in.release) release.push_back({p[0] - d.west, p[1] - d.south});
  scene.set_release(release);
  scene.set_north_arrow();
  scene.set_caption(map_caption(in));
  vtkImageData* image = scene.render(0, map_title(in, m));
  const std::string problem = blank_frame_problem(image_stats(image, d.view.scene_px, background_rgb));
  if (!problem.empty()) throw std::runtime_error(fmt::format("{}: renders blank: {}", in.map.file, problem));
  d.image = vtkSmartPointer<vtkImageData>::New();
  d.image->DeepCopy(image);  // the scene's own goes with it
  return d;
}

std::vector<fs::path> render_maps(const Options& opts) {
  const RunMaps run = read_run_maps(opts.out_dir, opts.dem);
  const fs::path dir = fs::path(opts.out_dir) / "png" / "maps";
  std::vector<fs::path> written;
  for (const std::string& name : opts.maps) {
    const HazardMap& m = hazard_map(name);
    const MapInput in = read_map_input(run, m);
    const MapDrawing d = draw_map(in, m, opts.range, opts.width, opts.height);
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw std::runtime_error(fmt::format("{}: cannot make the folder ({})", dir.string(), ec.message()));
    const fs::path png = dir / fmt::format("{}_{}.png", run.case_name, m.name);
    write_png(d.image, png, png_compression);
    written.push_back(png);
    if (!opts.quiet) {
      const auto [min, max] = opts.range ? *opts.range : map_range(in.map, m);
      std::fprintf(stdout, "wrote %s (%s %.4g .. %.4g, over %s)\n", png.string().c_str(), m.name, min, max,
                   in.dem_file.string().c_str());
      std::fflush(stdout);
    }
  }
  return written;
}

}  // namespace gransph::render
