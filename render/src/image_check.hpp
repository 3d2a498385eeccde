// Checks on a rendered picture: a broken OpenGL set-up gives a black or uniform image with no
// error, so the first frame of every sequence is checked.
#pragma once

#include <array>
#include <string>

class vtkImageData;

namespace gransph::render {

struct ImageStats {
  long pixels = 0;
  long distinct_from_first = 0;  // pixels differing from pixel (0, 0)
  long scene_not_background = 0; // pixels in the scene area that are not the background
};

// `scene_px` = x0 x1 y0 y1 in pixels (y from the bottom); `background` in 0..1.
ImageStats image_stats(vtkImageData* rgb, const std::array<double, 4>& scene_px,
                       const std::array<double, 3>& background);

// An empty string if the picture is fine, else what is wrong with it (one line).
std::string blank_frame_problem(const ImageStats& stats);

}  // namespace gransph::render
