// A hazard map drawn over its DEM (`gransph render --map NAME OUTDIR`): the DEM's hillshade in
// grey, the map's colour over it where the flow was, the release outlined, and the report's
// furniture — a title, a colour bar with units, a scale bar of a round length and a north arrow —
// drawn by the 2D Scene (OSMesa) and written as PNG, whole.
#pragma once

#include "map_input.hpp"
#include "scene.hpp"

#include "gransph/render/render.hpp"

#include <vtkImageData.h>
#include <vtkSmartPointer.h>

#include <filesystem>
#include <optional>
#include <utility>
#include <vector>

namespace gransph::render {

inline constexpr std::array<double, 3> release_rgb{0.12, 0.35, 0.86};  // the release's outline
inline constexpr double map_opacity = 0.65;  // the map's colour over the hillshade (the rest: the shade's grey)

// The grey of a hillshade value s in 0..1: stretched from the picture's 2nd to its 98th percentile
// (`lo`, `hi`) onto 60..240; a uniform shade (hi − lo < 0.01, e.g. a plane) as 60 + 180 s.
double shade_grey(double s, double lo, double hi);

// The smallest of 1, 1.25, 1.5, 2, 2.5, 3, 4, 5, 6, 7.5 × 10^k at or above v > 0 (a fifth of it, the
// colour bar's label step, is round too); 1 for v ≤ 0.
double round_top(double v);

// The colour range of `m`: 0 to round_top(its largest value).
std::pair<double, double> map_range(const Raster& map, const HazardMap& m);

// One RGB texel per map cell, row 0 the southern row (VTK's order): the hillshade's grey, and where
// the map has a value (not no-data; not 0 when `m.zero_is_empty`) map_opacity of its colour over
// it. `covered`: how many cells took a colour.
struct MapCells {
  vtkSmartPointer<vtkImageData> rgb;
  long covered = 0;
};
MapCells map_cells(const MapInput& in, const HazardMap& m, double min, double max);

// One map's picture, as the files get it, and where the map lies in it (for the tests): map point
// (E, N) is at view.to_pixel(E − west, N − south).
struct MapDrawing {
  vtkSmartPointer<vtkImageData> image;
  View2D view;
  double west = 0, south = 0;
};
MapDrawing draw_map(const MapInput& in, const HazardMap& m, const std::optional<std::pair<double, double>>& range,
                    int width, int height);

// `gransph render --map ...`: OUTDIR/png/maps/<case>_<map>.png per map asked. Returns the files.
std::vector<std::filesystem::path> render_maps(const Options& opts);

}  // namespace gransph::render
