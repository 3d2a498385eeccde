#include "bed/raster.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>

#include <fmt/format.h>
#include <gdal.h>
#include <ogr_srs_api.h>

#include "io/atomic_file.hpp"

namespace gransph {

namespace {
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

void register_drivers() {
  static std::once_flag once;
  std::call_once(once, [] {
    GDALAllRegister();
    CPLSetErrorHandler(CPLQuietErrorHandler);  // GDAL's messages come back as ours, not on stderr
  });
}

std::string last_gdal_error() {
  const char* m = CPLGetLastErrorMsg();
  return m && *m ? std::string(m) : std::string("no reason given");
}

struct Dataset {
  GDALDatasetH h;
  ~Dataset() {
    if (h) GDALClose(h);
  }
};
}  // namespace

std::array<int, 2> Raster::cell_of(double mx, double my) const {
  return {static_cast<int>(std::floor((mx - geotransform[0]) / geotransform[1])),
          static_cast<int>(std::floor((my - geotransform[3]) / geotransform[5]))};
}

double Raster::elevation(double mx, double my) const {
  // Fractional cell-centre coordinates.
  const double fc = (mx - geotransform[0]) / geotransform[1] - 0.5;
  const double fr = (my - geotransform[3]) / geotransform[5] - 0.5;
  if (!(fc >= -0.5 && fc <= columns - 0.5 && fr >= -0.5 && fr <= rows - 0.5)) return nan;
  const double cc = std::clamp(fc, 0.0, columns - 1.0), rr = std::clamp(fr, 0.0, rows - 1.0);
  const int c0 = std::min(static_cast<int>(cc), std::max(columns - 2, 0));
  const int r0 = std::min(static_cast<int>(rr), std::max(rows - 2, 0));
  const int c1 = std::min(c0 + 1, columns - 1), r1 = std::min(r0 + 1, rows - 1);
  const double u = cc - c0, v = rr - r0;
  const double z00 = at(c0, r0), z10 = at(c1, r0), z01 = at(c0, r1), z11 = at(c1, r1);
  return (1 - v) * ((1 - u) * z00 + u * z10) + v * ((1 - u) * z01 + u * z11);  // NaN if any is
}

Raster read_raster(const std::filesystem::path& file, const std::optional<MapWindow>& window) {
  register_drivers();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw RasterError(fmt::format("\"{}\": no such file", file.string()));
  Dataset ds{GDALOpen(file.string().c_str(), GA_ReadOnly)};
  if (!ds.h) throw RasterError(fmt::format("\"{}\": GDAL cannot read it as a raster ({})", file.string(), last_gdal_error()));
  Raster r;
  r.file = file.string();
  const int nx = GDALGetRasterXSize(ds.h), ny = GDALGetRasterYSize(ds.h);
  if (GDALGetRasterCount(ds.h) < 1 || nx < 2 || ny < 2)
    throw RasterError(fmt::format("\"{}\": has no band of at least 2 × 2 cells", file.string()));
  double g[6];
  if (GDALGetGeoTransform(ds.h, g) != CE_None)
    throw RasterError(fmt::format("\"{}\": has no georeferencing (geotransform); allowed: a georeferenced raster "
                                  "(assign one with gdal_translate -a_ullr ... -a_srs ...)", file.string()));
  if (g[2] != 0.0 || g[4] != 0.0 || !(g[1] > 0.0) || !(g[5] < 0.0))
    throw RasterError(fmt::format("\"{}\": is not a north-up grid (geotransform {} {} {} {} {} {}); allowed: north-up "
                                  "cells (warp it with gdalwarp)", file.string(), g[0], g[1], g[2], g[3], g[4], g[5]));
  if (const char* wkt = GDALGetProjectionRef(ds.h); wkt && *wkt) {
    r.crs_wkt = wkt;
    OGRSpatialReferenceH srs = OSRNewSpatialReference(wkt);
    if (srs) {
      if (const char* name = OSRGetName(srs)) r.crs_name = name;
      OSRDestroySpatialReference(srs);
    }
  }
  // The window: the whole cells that cover it.
  int c0 = 0, r0 = 0, c1 = nx, r1 = ny;
  if (window) {
    const double x_end = g[0] + nx * g[1], y_end = g[3] + ny * g[5];
    if (!(window->xmin < window->xmax && window->ymin < window->ymax))
      throw RasterError(fmt::format("[[{}, {}], [{}, {}]] is not [[xmin, ymin], [xmax, ymax]] with xmin < xmax and "
                                    "ymin < ymax", window->xmin, window->ymin, window->xmax, window->ymax));
    if (window->xmin < g[0] || window->xmax > x_end || window->ymin < y_end || window->ymax > g[3])
      throw RasterError(fmt::format("[[{}, {}], [{}, {}]] lies (partly) outside the raster \"{}\", which covers "
                                    "[[{}, {}], [{}, {}]] (map coordinates{}); allowed: a window inside it",
                                    window->xmin, window->ymin, window->xmax, window->ymax, file.string(), g[0],
                                    y_end, x_end, g[3], r.crs_name.empty() ? "" : ", " + r.crs_name));
    c0 = std::clamp(static_cast<int>(std::floor((window->xmin - g[0]) / g[1])), 0, nx - 1);
    c1 = std::clamp(static_cast<int>(std::ceil((window->xmax - g[0]) / g[1])), c0 + 2, nx);
    r0 = std::clamp(static_cast<int>(std::floor((window->ymax - g[3]) / g[5])), 0, ny - 1);
    r1 = std::clamp(static_cast<int>(std::ceil((window->ymin - g[3]) / g[5])), r0 + 2, ny);
    c0 = std::min(c0, c1 - 2), r0 = std::min(r0, r1 - 2);
  }
  r.columns = c1 - c0, r.rows = r1 - r0;
  r.column_offset = c0, r.row_offset = r0;
  r.geotransform = {g[0] + c0 * g[1], g[1], 0.0, g[3] + r0 * g[5], 0.0, g[5]};
  r.z.assign(static_cast<std::size_t>(r.columns) * r.rows, 0.0);
  GDALRasterBandH band = GDALGetRasterBand(ds.h, 1);
  if (GDALRasterIO(band, GF_Read, c0, r0, r.columns, r.rows, r.z.data(), r.columns, r.rows, GDT_Float64, 0, 0) != CE_None)
    throw RasterError(fmt::format("\"{}\": reading its cells failed ({})", file.string(), last_gdal_error()));
  int has_nodata = 0;
  const double nodata = GDALGetRasterNoDataValue(band, &has_nodata);
  for (double& v : r.z)
    if ((has_nodata && (v == nodata || (std::isnan(nodata) && std::isnan(v)))) || !std::isfinite(v)) v = nan;
  return r;
}

void write_geotiff(const std::filesystem::path& path, const Raster& grid, const std::vector<double>& values,
                   const std::string& description) {
  register_drivers();
  constexpr double nodata = -9999.0;
  GDALDriverH driver = GDALGetDriverByName("GTiff");
  if (!driver) throw Error(fmt::format("{}: GDAL has no GeoTIFF driver", path.string()));
  const std::filesystem::path tmp = temporary_name(path);
  char* options[] = {const_cast<char*>("COMPRESS=DEFLATE"), nullptr};
  GDALDatasetH ds = GDALCreate(driver, tmp.string().c_str(), grid.columns, grid.rows, 1, GDT_Float32, options);
  if (!ds) throw Error(fmt::format("{}: cannot create it ({})", tmp.string(), last_gdal_error()));
  double g[6];
  std::copy(grid.geotransform.begin(), grid.geotransform.end(), g);
  GDALSetGeoTransform(ds, g);
  if (!grid.crs_wkt.empty()) GDALSetProjection(ds, grid.crs_wkt.c_str());
  GDALRasterBandH band = GDALGetRasterBand(ds, 1);
  GDALSetRasterNoDataValue(band, nodata);
  GDALSetDescription(band, description.c_str());
  std::vector<float> out(values.size());
  for (std::size_t k = 0; k < values.size(); ++k) out[k] = std::isnan(values[k]) ? nodata : static_cast<float>(values[k]);
  const CPLErr io = GDALRasterIO(band, GF_Write, 0, 0, grid.columns, grid.rows, out.data(), grid.columns, grid.rows,
                                 GDT_Float32, 0, 0);
  GDALClose(ds);  // flushes
  if (io != CE_None) {
    std::filesystem::remove(tmp);
    throw Error(fmt::format("{}: writing failed ({})", tmp.string(), last_gdal_error()));
  }
  commit_file(tmp, path);
}

}  // namespace gransph
