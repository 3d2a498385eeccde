// Small runs with known positions and field values, written in the solver's format, and helpers
// to look at the pictures rendered from them.
#pragma once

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
std::array<double, 2> rotated(double x, double y, double degrees);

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
