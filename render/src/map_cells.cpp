// The map's cells coloured over the DEM's hillshade (map_picture.hpp).
#include "map_picture.hpp"

#include "colour_maps.hpp"
#include "hillshade.hpp"

#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>

namespace gransph::render {
namespace {

bool has_value(double v, const HazardMap& m) { return !std::isnan(v) && !(m.zero_is_empty && v <= 0); }

// The DEM's hillshade at each map cell's centre (bilinear between the DEM's cells; NaN off it).
std::vector<double> shade_on_map(const MapInput& in) {
  Raster shade = in.dem;
  shade.z = hillshade(in.dem);
  std::vector<double> out(in.map.z.size());
  for (int row = 0; row < in.map.rows; ++row)
    for (int col = 0; col < in.map.columns; ++col)
      out[static_cast<std::size_t>(row) * in.map.columns + col] =
          shade.elevation(in.map.centre_x(col), in.map.centre_y(row));
  return out;
}

// The 2nd and 98th percentiles of the finite values.
std::pair<double, double> percentiles(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return std::isnan(x); }), v.end());
  if (v.empty()) return {0.0, 1.0};
  std::sort(v.begin(), v.end());
  auto at = [&](double f) { return v[static_cast<std::size_t>(std::lround(f * static_cast<double>(v.size() - 1)))]; };
  return {at(0.02), at(0.98)};
}

}  // namespace

double shade_grey(double s, double lo, double hi) {
  if (!(hi - lo >= 0.01)) return 60 + 180 * std::clamp(s, 0.0, 1.0);
  return 60 + 180 * std::clamp((s - lo) / (hi - lo), 0.0, 1.0);
}

double round_top(double v) {
  if (!(v > 0) || !std::isfinite(v)) return 1.0;
  const double decade = std::pow(10.0, std::floor(std::log10(v)));
  for (double m : {1.0, 1.25, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 7.5, 10.0})
    if (m * decade >= v * (1 - 1e-12)) return m * decade;
  return 10 * decade;
}

std::pair<double, double> map_range(const Raster& map, const HazardMap& m) {
  double top = -INFINITY;
  for (double v : map.z)
    if (has_value(v, m)) top = std::max(top, v);
  return {0.0, round_top(top)};
}

MapCells map_cells(const MapInput& in, const HazardMap& m, double min, double max) {
  const std::vector<double> shade = shade_on_map(in);
  const auto [lo, hi] = percentiles(shade);
  const auto lut = make_lookup_table(m.map, min, max, false);
  MapCells out;
  out.rgb = vtkSmartPointer<vtkImageData>::New();
  out.rgb->SetDimensions(in.map.columns, in.map.rows, 1);
  out.rgb->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* px = static_cast<unsigned char*>(out.rgb->GetScalarPointer());
  for (int row = 0; row < in.map.rows; ++row)
    for (int col = 0; col < in.map.columns; ++col) {
      const std::size_t k = static_cast<std::size_t>(row) * in.map.columns + col;
      const double s = shade[k];
      const double grey = std::isnan(s) ? 200.0 : shade_grey(s, lo, hi);  // off the DEM: a plain light grey
      double rgb[3] = {grey, grey, grey};
      if (has_value(in.map.z[k], m)) {
        double c[3];
        lut->GetColor(std::clamp(in.map.z[k], min, max), c);
        for (int i = 0; i < 3; ++i) rgb[i] = (1 - map_opacity) * grey + map_opacity * 255 * c[i];
        ++out.covered;
      }
      // VTK's rows run from the south.
      unsigned char* q = px + 3 * (static_cast<std::size_t>(in.map.rows - 1 - row) * in.map.columns + col);
      for (int i = 0; i < 3; ++i) q[i] = static_cast<unsigned char>(std::lround(std::clamp(rgb[i], 0.0, 255.0)));
    }
  return out;
}

}  // namespace gransph::render
