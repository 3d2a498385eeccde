// What a hazard-map picture is drawn from: a run's map (OUTDIR/maps/<name>.tif), the DEM it ran on
// (run.json's georeferencing.dem_file, or --dem) cropped around the map, and the release polygon
// (run.json's case.release.polygon), all in the rasters' map coordinates.
#pragma once

#include "bed/raster.hpp"
#include "gransph/render/fields.hpp"

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace gransph::render {

struct MapInput {
  std::string case_name;                         // run.json's case.case.name
  double time = 0;                               // run.json's simulated_time [s]: the deposit's
  std::string crs_name;                          // georeferencing.crs_name ("" when the DEM has none)
  std::filesystem::path dem_file;                // the DEM read
  Raster map;                                    // the map (NaN: no data)
  Raster dem;                                    // the DEM over the map's extent, a cell beyond it where it has one
  std::vector<std::array<double, 2>> release;    // the release polygon (map coordinates)
};

// The run's record and maps: run.json, once per picture set.
struct RunMaps {
  std::filesystem::path dir;
  std::string case_name, crs_name;
  double time = 0;
  std::filesystem::path dem_file;
  std::vector<std::array<double, 2>> release;
};

// Reads OUTDIR/run.json and finds the DEM: `dem_override` (--dem) if given, else
// georeferencing.dem_file — as it is when absolute, else in the case file's folder (run.json's
// case_file, as given to `gransph run`) from here or from the output folder's parent. Throws std::runtime_error naming the file and what to do: no run.json,
// a run without a DEM (no georeferencing), a DEM that is not there.
RunMaps read_run_maps(const std::filesystem::path& out_dir, const std::string& dem_override);

// The map `m` of `run` and the DEM around it. Throws std::runtime_error naming the file: a run
// without maps/, a map that is missing or unreadable, a DEM that does not cover the map.
MapInput read_map_input(const RunMaps& run, const HazardMap& m);

}  // namespace gransph::render
