#include "map_input.hpp"

#include <nlohmann/json.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <stdexcept>

namespace fs = std::filesystem;

namespace gransph::render {
namespace {

// The DEM the run stood on: --dem, else run.json's dem_file where it can be found.
fs::path find_dem(const fs::path& out_dir, const nlohmann::json& j, const std::string& dem_override) {
  const fs::path rj = out_dir / "run.json";
  if (!dem_override.empty()) {
    std::error_code ec;
    if (!fs::is_regular_file(dem_override, ec))
      throw std::runtime_error(fmt::format("--dem {}: no such file; allowed: the DEM the run stood on "
                                           "(run.json's georeferencing.dem_file)", dem_override));
    return dem_override;
  }
  if (!j.contains("georeferencing") || !j["georeferencing"].contains("dem_file"))
    throw std::runtime_error(fmt::format("{}: has no georeferencing.dem_file: not a run on a DEM "
                                         "(bed.surface_file), which is what --map draws", rj.string()));
  const fs::path given = j["georeferencing"]["dem_file"].get<std::string>();
  std::vector<fs::path> tried;
  if (given.is_absolute()) {
    tried.push_back(given);
  } else {
    // The loader reads it relative to the case file's folder, and the case file is as it was given
    // on the command line: relative to where the run was started, which run.json does not say —
    // here, or where the output folder is (`--out RUN` started beside it).
    const fs::path case_dir = fs::path(j.value("case_file", std::string())).parent_path();
    for (const fs::path& start : {fs::path(), out_dir.parent_path()}) {
      const fs::path f = fs::absolute(start / case_dir / given).lexically_normal();
      if (std::find(tried.begin(), tried.end(), f) == tried.end()) tried.push_back(f);
    }
  }
  for (const fs::path& f : tried) {
    std::error_code ec;
    if (fs::is_regular_file(f, ec)) return f;
  }
  std::string where;
  for (const fs::path& f : tried) where += (where.empty() ? "" : " nor ") + f.string();
  throw std::runtime_error(fmt::format("{}: the DEM georeferencing.dem_file = \"{}\" is not at {}; pass the DEM "
                                       "the run stood on with --dem FILE", rj.string(), given.string(), where));
}

}  // namespace

RunMaps read_run_maps(const fs::path& out_dir, const std::string& dem_override) {
  RunMaps r;
  r.dir = out_dir;
  const fs::path rj = out_dir / "run.json";
  std::ifstream in(rj);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot read it (not a run's output folder?)", rj.string()));
  nlohmann::json j;
  try {
    in >> j;
    const auto& c = j.at("case");
    r.case_name = c.at("case").at("name").get<std::string>();
    r.time = j.value("simulated_time", 0.0);
    if (j.contains("georeferencing")) r.crs_name = j["georeferencing"].value("crs_name", std::string());
    if (c.contains("release") && c["release"].contains("polygon"))
      for (const auto& p : c["release"]["polygon"]) r.release.push_back({p.at(0).get<double>(), p.at(1).get<double>()});
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(fmt::format("{}: not a run record gransph can read ({})", rj.string(), e.what()));
  }
  r.dem_file = find_dem(out_dir, j, dem_override);
  return r;
}

MapInput read_map_input(const RunMaps& run, const HazardMap& m) {
  MapInput in;
  in.case_name = run.case_name, in.time = run.time, in.crs_name = run.crs_name;
  in.dem_file = run.dem_file, in.release = run.release;
  const fs::path dir = run.dir / "maps", file = dir / (std::string(m.name) + ".tif");
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw std::runtime_error(fmt::format("{}: no such folder: the run wrote no hazard maps (they are written at the "
                                         "end of a 3D run on a DEM; run it to its end, or continue it)", dir.string()));
  try {
    in.map = read_raster(file);
  } catch (const RasterError& e) {
    throw std::runtime_error(fmt::format("--map {}: {}", m.name, e.what()));
  }
  const auto& g = in.map.geotransform;
  const MapWindow own{g[0], g[3] + in.map.rows * g[5], g[0] + in.map.columns * g[1], g[3]};
  // A cell beyond the map on every side, for Horn's window at its edges; the map's own extent
  // when the DEM ends there.
  const double mx = in.map.cell_x(), my = in.map.cell_y();
  const MapWindow wider{own.xmin - mx, own.ymin - my, own.xmax + mx, own.ymax + my};
  try {
    try {
      in.dem = read_raster(in.dem_file, wider);
    } catch (const RasterError&) {
      in.dem = read_raster(in.dem_file, own);
    }
  } catch (const RasterError& e) {
    throw std::runtime_error(fmt::format("the DEM for {}: {}", file.string(), e.what()));
  }
  return in;
}

}  // namespace gransph::render
