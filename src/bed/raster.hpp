#pragma once
// A digital elevation model read through GDAL (GeoTIFF, ESRI ASCII grid, anything GDAL reads), and
// maps written back on its grid as GeoTIFF. North-up grids only (GDAL's geotransform without
// rotation terms); the map coordinates are the raster's own (its CRS, kept as WKT).
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace gransph {

// A failure to read or write a raster: one line saying what and why (the caller adds the key).
struct RasterError : Error {
  using Error::Error;
};

// A crop in map coordinates: [xmin, xmax] × [ymin, ymax].
struct MapWindow {
  double xmin, ymin, xmax, ymax;
};

struct Raster {
  int columns = 0, rows = 0;
  // GDAL's geotransform: the upper-left corner of cell (col, row) at map (g0 + col g1, g3 + row g5).
  std::array<double, 6> geotransform{0.0, 1.0, 0.0, 0.0, 0.0, -1.0};
  std::string crs_wkt;   // the coordinate reference system (empty: none given)
  std::string crs_name;  // its short name ("WGS 84 / UTM zone 17N"), or ""
  std::string file;      // where it came from
  int column_offset = 0, row_offset = 0;  // of the window in the file's grid
  std::vector<double> z;  // row by row from the north; NaN where there is no data

  double cell_x() const { return geotransform[1]; }
  double cell_y() const { return -geotransform[5]; }  // > 0 for a north-up grid
  double at(int col, int row) const { return z[static_cast<std::size_t>(row) * columns + col]; }
  // Map coordinates of a cell's centre.
  double centre_x(int col) const { return geotransform[0] + (col + 0.5) * geotransform[1]; }
  double centre_y(int row) const { return geotransform[3] + (row + 0.5) * geotransform[5]; }
  // Bilinear between the cell centres (constant half a cell beyond the outer ones); NaN off the
  // grid or where one of the four cells has no data.
  double elevation(double mx, double my) const;
  // The cell holding a map point (may lie off the grid).
  std::array<int, 2> cell_of(double mx, double my) const;
};

// Band 1 of `file`, cropped to `window` (whole cells covering it; the whole raster without one).
// Throws RasterError: no such file, not a raster, rotated, window outside the raster.
Raster read_raster(const std::filesystem::path& file, const std::optional<MapWindow>& window = std::nullopt);

// `values` (row by row, as Raster::z; NaN: no data) on `grid`'s cells, georeferenced as it is, as
// a one-band Float32 GeoTIFF with `description` and no-data −9999, written atomically.
void write_geotiff(const std::filesystem::path& path, const Raster& grid, const std::vector<double>& values,
                   const std::string& description);

}  // namespace gransph
