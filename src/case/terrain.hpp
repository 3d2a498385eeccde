#pragma once
// The loader's part for 3D terrain (case/loader.cpp calls it): bed.surface_file read through GDAL,
// cropped and resampled once into the case's Surface, and the [release] checked against it — what
// only the rasters can tell: a window outside the raster, no data under the release, a slope the
// dummy layers cannot follow. Every error names the key, the cell and the fix.
#include <filesystem>
#include <functional>
#include <string>

#include <toml++/toml.h>

#include "case/case.hpp"

namespace gransph {

// fail(section, key, what) throws (the loader's CaseError, naming the file and any --set).
using TerrainFail = std::function<void(const std::string& section, const std::string& key, const std::string& what)>;

// Reads the rasters and builds c.surface and the case's Bed on it (and c.release_top,
// c.release_thickness). No DEM: refuses release keys.
void resolve_terrain(Case& c, const toml::table& raw, const std::filesystem::path& case_dir, const TerrainFail& fail);

// x,y rows [m] of a CSV file (a first line that is not two numbers is a header; blank lines and #
// comments skipped): bed.profile_file, release.polygon_file. Errors through fail(section, key, …).
std::vector<std::array<double, 2>> read_points(const std::filesystem::path& path, const TerrainFail& fail,
                                               const char* section, const char* key);

// Even–odd test of a map point against a polygon.
bool inside_polygon(const std::vector<std::array<double, 2>>& polygon, double x, double y);

// Dummy layers under a bed of `layers` × Δx: the widest gap they would leave in a layer where the
// ground leans by `slope` [rad] against the frame and bulges by `convexity` [1/m], in Δx.
double predicted_layer_gap(double slope, double convexity, int layers, double dx);

}  // namespace gransph
