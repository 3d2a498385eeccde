#include "case/terrain.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "bed/bed.hpp"
#include "bed/raster.hpp"
#include "bed/surface.hpp"
#include "reference/analytic.hpp"

namespace gransph {

namespace {
using Points = std::vector<std::array<double, 2>>;
namespace fs = std::filesystem;

fs::path relative_to(const fs::path& dir, const std::string& file) {
  return fs::path(file).is_absolute() ? fs::path(file) : dir / file;
}

}  // namespace

Points read_points(const fs::path& path, const TerrainFail& fail, const char* section, const char* key) {
  std::ifstream in(path);
  if (!in) fail(section, key, fmt::format("cannot read \"{}\"; allowed: a CSV file of x,y rows", path.string()));
  Points out;
  std::string line;
  bool first = true;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    double x = 0, y = 0;
    char comma = 0, rest = 0;
    std::istringstream ss(line);
    const bool ok = (ss >> x >> comma >> y) && comma == ',' && !(ss >> rest) && std::isfinite(x) && std::isfinite(y);
    if (!ok && std::exchange(first, false)) continue;
    first = false;
    if (!ok) fail(section, key, fmt::format("{} line {}: not x,y; allowed: two numbers [m] separated by a comma", path.string(), n));
    out.push_back({x, y});
  }
  return out;
}

namespace {

std::shared_ptr<const Raster> read_dem(const fs::path& path, const std::optional<MapWindow>& window,
                                       const TerrainFail& fail, const char* section, const char* key) {
  try {
    return std::make_shared<const Raster>(read_raster(path, window));
  } catch (const RasterError& e) {
    const std::string what = e.what();
    // A window outside the raster is the window's fault, not the file's.
    if (window && what.find("outside the raster") != std::string::npos)
      fail("bed", "surface_window", what + " — move or shrink the window");
    fail(section, key, what);
  }
  return nullptr;
}

std::string cell_text(const Raster& r, double mx, double my) {
  const auto [col, row] = r.cell_of(mx, my);
  return fmt::format("cell (column {}, row {}) of \"{}\" at map ({:.6g}, {:.6g})", col + r.column_offset,
                     row + r.row_offset, r.file, mx, my);
}
}  // namespace

bool inside_polygon(const Points& polygon, double x, double y) {
  bool in = false;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const auto& a = polygon[i];
    const auto& b = polygon[j];
    if ((a[1] > y) != (b[1] > y) && x < (b[0] - a[0]) * (y - a[1]) / (b[1] - a[1]) + a[0]) in = !in;
  }
  return in;
}

double predicted_layer_gap(double slope, double convexity, int layers, double dx) {
  // In a layer the sites lie Δx apart across the lean and Δx / cos β along it; the deepest layer's
  // spread over a bulge of curvature κ by (1 + depth κ). The widest gap: half the cell's diagonal.
  const double c = std::cos(slope);
  return 0.5 * std::sqrt(1.0 + 1.0 / (c * c)) * (1.0 + std::max(0.0, convexity) * layers * dx);
}

namespace {

// No DEM: the [release] keys and bed.surface_window have nothing to act on.
void refuse_terrain_keys(const Case& c, const toml::table& raw, const TerrainFail& fail) {
  for (const char* key : {"polygon", "polygon_file", "depth", "surface_file"})
    if (raw["release"][key].node() && !(std::string(key) == "polygon" && c.release_polygon.empty()) &&
        !(std::string(key) == "depth" && c.release_depth == 0.0) &&
        !(std::string(key) == "polygon_file" && c.release_polygon_file.empty()) &&
        !(std::string(key) == "surface_file" && c.release_surface_file.empty()))
      fail("release", key, "is for a bed on a DEM; allowed: with bed.surface_file (or leave [release] out)");
  if (!c.surface_window.empty()) fail("bed", "surface_window", "crops bed.surface_file, which is not given");
}

// A DEM: a 3D collapse, with none of the keys of a column on a straight bed or profile.
void check_terrain_setup(const Case& c, const TerrainFail& fail) {
  if (c.dimension != 3) fail("bed", "surface_file", "is for 3D; allowed: with case.dimension = 3");
  if (c.setup != "collapse") fail("bed", "surface_file", "is for setup = \"collapse\"");
  const std::pair<std::string, bool> column_only[] = {
      {"bed.profile", !c.profile.empty()},   {"bed.runout_length", c.runout_length > 0.0},
      {"bed.front_wall", c.front_wall},      {"column.shape", c.shape != "box"},
      {"column.depth", c.depth > 0.0},       {"column.radius", c.radius > 0.0},
      {"column.position", c.position > 0.0}};
  for (const auto& [full, set] : column_only)
    if (set) {
      const auto dot = full.find('.');
      fail(full.substr(0, dot), full.substr(dot + 1), "is for a column on a straight bed or profile; allowed: leave it "
                                                      "out with bed.surface_file (the material is the [release])");
    }
}

// The release polygon (release.polygon or the points of release.polygon_file) and one of
// release.depth and release.surface_file. Returns the polygon's key, for the errors that follow.
const char* resolve_release_polygon(Case& c, const toml::table& raw, const fs::path& case_dir, const TerrainFail& fail) {
  if (raw["release"]["polygon"].node() && !c.release_polygon_file.empty())
    fail("release", "polygon_file", "given with release.polygon; allowed: one of the two");
  if (!c.release_polygon_file.empty())
    c.release_polygon = read_points(relative_to(case_dir, c.release_polygon_file), fail, "release", "polygon_file");
  const char* pkey = c.release_polygon_file.empty() ? "polygon" : "polygon_file";
  if (c.release_polygon.empty())
    fail("release", "polygon", "missing; required with bed.surface_file: the release area [[x, y], ...] in the DEM's "
                               "map coordinates");
  if (c.release_polygon.size() < 3)
    fail("release", pkey, fmt::format("has {} points; allowed: at least 3", c.release_polygon.size()));
  const bool by_depth = c.release_depth > 0.0, by_surface = !c.release_surface_file.empty();
  if (by_depth == by_surface)
    fail("release", by_depth ? "surface_file" : "depth",
         by_depth ? "given with release.depth; allowed: one of the two"
                  : "missing; allowed: release.depth > 0 [m] (normal to the slope), or release.surface_file");
  return pkey;
}

// The ground (bed.surface_file, cropped to bed.surface_window) and the bed under the release.
struct Rasters {
  std::shared_ptr<const Raster> dem, bed;
  bool windowed;
};

// The DEM, cropped, and the bed: with release.surface_file, the sliding surface under the release
// where it lies below the ground, the ground elsewhere (the material outside the release is bed);
// without, the ground. Sets c.release_top with release.surface_file.
Rasters read_rasters(Case& c, const fs::path& case_dir, const TerrainFail& fail) {
  std::optional<MapWindow> window;
  if (!c.surface_window.empty()) {
    if (c.surface_window.size() != 2)
      fail("bed", "surface_window", fmt::format("has {} points; allowed: [[xmin, ymin], [xmax, ymax]]", c.surface_window.size()));
    window = MapWindow{c.surface_window[0][0], c.surface_window[0][1], c.surface_window[1][0], c.surface_window[1][1]};
  }
  std::shared_ptr<const Raster> dem = read_dem(relative_to(case_dir, c.surface_file), window, fail, "bed", "surface_file");
  if (c.release_surface_file.empty()) return {dem, dem, window.has_value()};
  auto slide = read_dem(relative_to(case_dir, c.release_surface_file), window, fail, "release", "surface_file");
  if (slide->columns != dem->columns || slide->rows != dem->rows || slide->geotransform != dem->geotransform)
    fail("release", "surface_file", fmt::format("its grid ({} × {} cells from map ({}, {}), {} m) is not "
                                                "bed.surface_file's ({} × {} from ({}, {}), {} m); allowed: the same "
                                                "cells (gdalwarp -te ... -tr ... onto the DEM's grid)",
                                                slide->columns, slide->rows, slide->geotransform[0],
                                                slide->geotransform[3], slide->cell_x(), dem->columns, dem->rows,
                                                dem->geotransform[0], dem->geotransform[3], dem->cell_x()));
  auto lower = std::make_shared<Raster>(*dem);
  for (int row = 0; row < lower->rows; ++row)
    for (int col = 0; col < lower->columns; ++col) {
      const std::size_t k = static_cast<std::size_t>(row) * lower->columns + col;
      if (!std::isnan(slide->z[k]) && inside_polygon(c.release_polygon, lower->centre_x(col), lower->centre_y(row)))
        lower->z[k] = std::min(lower->z[k], slide->z[k]);
    }
  c.release_top = dem;
  return {dem, lower, window.has_value()};
}

// The release on the DEM: the polygon inside it, over cells with data and holding one cell centre
// at least; c.release_thickness its greatest vertical thickness (release.surface_file) or
// release.depth. Returns the number of cell centres inside the polygon.
double resolve_release_on_dem(Case& c, const Rasters& rasters, const char* pkey, const TerrainFail& fail) {
  const Raster& r = *rasters.dem;
  const Raster& bed = *rasters.bed;
  const bool by_surface = !c.release_surface_file.empty();
  const double x_end = r.geotransform[0] + r.columns * r.cell_x(), y_end = r.geotransform[3] - r.rows * r.cell_y();
  for (std::size_t k = 0; k < c.release_polygon.size(); ++k) {
    const auto& q = c.release_polygon[k];
    if (!(q[0] >= r.geotransform[0] && q[0] <= x_end && q[1] >= y_end && q[1] <= r.geotransform[3]))
      fail("release", pkey, fmt::format("point {} ({:.6g}, {:.6g}) lies outside the DEM{} [[{:.6g}, {:.6g}], [{:.6g}, "
                                        "{:.6g}]]; allowed: a polygon inside it", k + 1, q[0], q[1],
                                        rasters.windowed ? "'s window" : "", r.geotransform[0], y_end, x_end,
                                        r.geotransform[3]));
  }
  double thickness = c.release_depth, cells_inside = 0;
  for (int row = 0; row < r.rows; ++row)
    for (int col = 0; col < r.columns; ++col) {
      const double mx = r.centre_x(col), my = r.centre_y(row);
      if (!inside_polygon(c.release_polygon, mx, my)) continue;
      ++cells_inside;
      if (std::isnan(r.at(col, row)) || std::isnan(bed.at(col, row)))
        fail("release", pkey, fmt::format("covers {}, which has no data; allowed: a release over cells with data — "
                                          "move the polygon off it, or fill the DEM (gdal_fillnodata.py)",
                                          cell_text(r, mx, my)));
      if (by_surface) thickness = std::max(thickness, r.at(col, row) - bed.at(col, row));
    }
  if (cells_inside == 0)
    fail("release", pkey, "holds no cell centre of the DEM; allowed: a polygon at least a cell wide");
  if (by_surface && !(thickness > 0.0))
    fail("release", "surface_file", "lies nowhere below bed.surface_file inside release.polygon: nothing to release");
  c.release_thickness = thickness;
  return cells_inside;
}

// The bed resampled in its mean plane's frame (c.surface), the case's Bed on it (its inclination,
// length and width are the surface's: implied_by_bed), and the release thickness normal to the
// mean plane.
void resolve_surface(Case& c, const toml::table& raw, const Rasters& rasters, const TerrainFail& fail) {
  if (!raw["bed"]["surface_resample"].node()) c.surface_resample = c.particle_spacing;
  try {
    c.surface = std::make_shared<const Surface>(rasters.bed, c.surface_resample);
  } catch (const RasterError& e) {
    fail("bed", "surface_file", e.what());
  }
  const Surface& s = *c.surface;
  c.bed = std::make_shared<const Bed>(c.surface);
  if (!c.release_surface_file.empty()) c.release_thickness *= std::cos(reference::radians(s.inclination()));
  if (s.inclination() > 80.0)
    fail("bed", "surface_file", fmt::format("its mean plane falls at {:.3g} deg; allowed: at most 80", s.inclination()));
}

// The release's volume from the rasters: the polygon's map area times the mean vertical thickness
// over the DEM cells inside it (between the two rasters, or release.depth over the normal's
// vertical part).
double release_volume(const Case& c, const Rasters& rasters, double cells_inside) {
  const Raster& r = *rasters.dem;
  const Raster& bed = *rasters.bed;
  const Surface& s = *c.surface;
  double area = 0, thickness_sum = 0;
  for (std::size_t i = 0, j = c.release_polygon.size() - 1; i < c.release_polygon.size(); j = i++)
    area += (c.release_polygon[j][0] - c.release_polygon[i][0]) * (c.release_polygon[j][1] + c.release_polygon[i][1]);
  area = 0.5 * std::abs(area);
  for (int row = 0; row < r.rows; ++row)
    for (int col = 0; col < r.columns; ++col) {
      const double mx = r.centre_x(col), my = r.centre_y(row);
      if (!inside_polygon(c.release_polygon, mx, my)) continue;
      double vertical = r.at(col, row) - bed.at(col, row);
      if (c.release_surface_file.empty()) {
        const Eigen::Vector3d f = s.frame_of_world(Eigen::Vector3d(mx - s.map_origin_x(), r.at(col, row), s.map_origin_y() - my));
        vertical = c.release_depth / (s.to_world() * s.normal_at(f.x(), f.z())).y();
      }
      thickness_sum += vertical;
    }
  return area * thickness_sum / cells_inside;
}

// A slope the dummy layers can follow: in each layer no gap over 0.85 Δx (as on a profile).
void check_dummy_layers(const Case& c, const Raster& dem, const TerrainFail& fail) {
  const Surface& s = *c.surface;
  const int layers = static_cast<int>(std::ceil(2.0 * c.smoothing_ratio - 1e-9));
  for (int k = 0; k < s.nz(); ++k)
    for (int i = 0; i < s.nx(); ++i) {
      if (std::isnan(s.node_y(i, k))) continue;
      const double beta = s.node_slope(i, k), kappa = s.node_convexity(i, k);
      const double gap = predicted_layer_gap(beta, kappa, layers, c.particle_spacing);
      if (gap > 0.85) {
        const Eigen::Vector2d m = s.map_of(Eigen::Vector3d(s.x0() + i * s.spacing(), s.node_y(i, k), s.z0() + k * s.spacing()));
        fail("bed", "surface_file",
             fmt::format("the boundary cannot follow the ground at {}: it leans {:.3g} deg against the mean plane "
                         "({:.3g} deg) and bulges with a radius of {:.3g} m, which opens gaps of {:.2f} Δx between the "
                         "dummy particles (allowed: 0.85 Δx); fix: crop bed.surface_window to the slope the material "
                         "runs on, smooth the ground with a coarser bed.surface_resample, or refine "
                         "numerics.particle_spacing", cell_text(dem, m.x(), m.y()), reference::degrees(beta), s.inclination(),
                         kappa > 0 ? 1.0 / kappa : INFINITY, gap));
      }
    }
}

}  // namespace

void resolve_terrain(Case& c, const toml::table& raw, const fs::path& case_dir, const TerrainFail& fail) {
  if (c.surface_file.empty()) {
    refuse_terrain_keys(c, raw, fail);
    return;
  }
  check_terrain_setup(c, fail);
  const char* pkey = resolve_release_polygon(c, raw, case_dir, fail);
  const Rasters rasters = read_rasters(c, case_dir, fail);
  const double cells_inside = resolve_release_on_dem(c, rasters, pkey, fail);
  resolve_surface(c, raw, rasters, fail);
  c.release_volume = release_volume(c, rasters, cells_inside);
  check_dummy_layers(c, *rasters.dem, fail);
}

}  // namespace gransph
