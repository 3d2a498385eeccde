#include "image_check.hpp"

#include <vtkImageData.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace gransph::render {

ImageStats image_stats(vtkImageData* rgb, const std::array<double, 4>& scene_px,
                       const std::array<double, 3>& background) {
  ImageStats st;
  int dims[3];
  rgb->GetDimensions(dims);
  const int nc = rgb->GetNumberOfScalarComponents();
  if (nc < 3 || rgb->GetScalarType() != VTK_UNSIGNED_CHAR) return st;
  const auto* p = static_cast<const unsigned char*>(rgb->GetScalarPointer());
  const int bg[3] = {int(std::lround(background[0] * 255)), int(std::lround(background[1] * 255)),
                     int(std::lround(background[2] * 255))};
  const int x0 = std::max(0, int(scene_px[0])), x1 = std::min(dims[0], int(scene_px[1]));
  const int y0 = std::max(0, int(scene_px[2])), y1 = std::min(dims[1], int(scene_px[3]));
  for (int y = 0; y < dims[1]; ++y)
    for (int x = 0; x < dims[0]; ++x) {
      const unsigned char* q = p + (static_cast<long>(y) * dims[0] + x) * nc;
      ++st.pixels;
      st.distinct_from_first += q[0] != p[0] || q[1] != p[1] || q[2] != p[2];
      if (x >= x0 && x < x1 && y >= y0 && y < y1) {
        const int d = std::abs(q[0] - bg[0]) + std::abs(q[1] - bg[1]) + std::abs(q[2] - bg[2]);
        st.scene_not_background += d > 6;
      }
    }
  return st;
}

std::string blank_frame_problem(const ImageStats& st) {
  if (st.pixels == 0) return "the picture is empty (0 pixels)";
  if (st.distinct_from_first == 0)
    return "the picture is uniform (every pixel the same colour): OpenGL drew nothing "
           "(is libOSMesa linked before libGL?)";
  if (st.scene_not_background == 0)
    return "no particle was drawn (the scene area is all background): no particles in view";
  return {};
}

}  // namespace gransph::render
