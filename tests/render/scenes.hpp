// Small runs with known positions and field values, written in the solver's format, and helpers
// to look at the pictures rendered from them.
#pragma once

#include "gransph/render/render.hpp"
#include "synthetic_series.hpp"

#include <vtkImageData.h>
#include <vtkSmartPointer.h>

#include <array>
#include <filesystem>
#include <string>

namespace gransph::render::testing {

constexpr double dx = 0.01;  // particle spacing of the test scenes [m]

// A bed (two rows of boundary particles below y = 0, x in [0, 1]) with two 20 x 20 blocks of
// material on it: "low" centred at (0.2, 0.1) with plastic_strain 0 and speed 2.0, and "high"
// centred at (0.7, 0.1) with plastic_strain 1.5 and speed 0. Rotated by `degrees` about the origin.
synthetic::Particles two_blocks(double degrees = 0);
// xmin xmax ymin ymax of all the particles of `p`, as the renderer frames them.
std::array<double, 4> bounds_of(const synthetic::Particles& p);
std::array<double, 2> rotated(double x, double y, double degrees);

// A 3D box of 30 x 20 x 10 material particles (x in [0, 0.3], y in [0, 0.2], z in [0, 0.1]) on a
// bed (two layers of boundary particles below y = 0, x in [-0.05, 0.35], z as the box), field
// data dimension = 3. plastic_strain is a band about the diagonal plane x/0.3 + y/0.2 = 1 (a
// slip surface from the top upslope edge to the bottom downslope edge): box3d_strain. speed
// tells the two halves across the channel apart: 1.0 at z < 0.05, 2.0 at z > 0.05.
synthetic::Particles box3d();
double box3d_strain(double x, double y);
inline constexpr int box3d_n[3] = {30, 20, 10};
// The centre of box particle (i, j, k).
inline std::array<double, 3> box3d_at(int i, int j, int k) {
  return {(i + 0.5) * dx, (j + 0.5) * dx, (k + 0.5) * dx};
}

// Render options for the run in `dir` at w x h pixels, quiet.
Options options_for(const std::filesystem::path& dir, int w, int h);
// What render::run(o) throws (its one line), or "(no error)".
std::string error_of(const Options& o);

// A fresh, empty folder under the system temp folder; removed by the destructor unless
// GRANSPH_RENDER_TEST_KEEP is set (then its path is printed).
struct TempDir {
  TempDir();
  ~TempDir();
  std::filesystem::path path;
};

vtkSmartPointer<vtkImageData> read_png(const std::filesystem::path& png);
std::array<int, 3> pixel(vtkImageData* image, double px, double py);  // px, py from bottom-left
// Largest channel difference between a pixel and a colour in 0..1.
int distance(const std::array<int, 3>& rgb, const double colour[3]);
// Pixels in [x0, x1) x [y0, y1) that are not the background.
long non_background(vtkImageData* image, int x0, int x1, int y0, int y1);

}  // namespace gransph::render::testing
