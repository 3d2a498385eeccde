#include "scenes.hpp"

#include "scene.hpp"
#include "reference/analytic.hpp"

#include <vtkNew.h>
#include <vtkPNGReader.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace fs = std::filesystem;

namespace gransph::render::testing {

std::array<double, 2> rotated(double x, double y, double degrees) {
  const double a = degrees * gransph::reference::degree, c = std::cos(a), s = std::sin(a);
  return {c * x - s * y, s * x + c * y};
}

std::array<double, 4> bounds_of(const synthetic::Particles& p) {
  std::array<double, 4> b{1e300, -1e300, 1e300, -1e300};
  for (const auto& x : p.x) {
    b[0] = std::min(b[0], x[0]), b[1] = std::max(b[1], x[0]);
    b[2] = std::min(b[2], x[1]), b[3] = std::max(b[3], x[1]);
  }
  return b;
}

synthetic::Particles two_blocks(double degrees) {
  synthetic::Particles p;
  auto add = [&](double x, double y, int kind, double strain, double speed) {
    const auto r = rotated(x, y, degrees);
    p.add(r[0], r[1], kind, strain, speed);
  };
  for (int row = 0; row < 2; ++row)
    for (int i = 0; i <= 100; ++i) add(i * dx, -(row + 0.5) * dx, 1, 0, 0);
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 20; ++i) {
      add(0.1 + (i + 0.5) * dx, (j + 0.5) * dx, 0, 0.0, 2.0);
      add(0.6 + (i + 0.5) * dx, (j + 0.5) * dx, 0, 1.5, 0.0);
    }
  return p;
}

double box3d_strain(double x, double y) {
  // Distance to the plane x/0.3 + y/0.2 = 1; the band is 3 spacings wide on each side.
  const double d = std::abs(x / 0.3 + y / 0.2 - 1) / std::hypot(1 / 0.3, 1 / 0.2);
  return 1.5 * std::max(0.0, 1 - d / (3 * dx));
}

synthetic::Particles box3d() {
  synthetic::Particles p;
  p.dimension = 3;
  for (int layer = 0; layer < 2; ++layer)
    for (int k = 0; k < box3d_n[2]; ++k)
      for (int i = -5; i < box3d_n[0] + 5; ++i) p.add((i + 0.5) * dx, -(layer + 0.5) * dx, (k + 0.5) * dx, 1, 0, 0);
  for (int k = 0; k < box3d_n[2]; ++k)
    for (int j = 0; j < box3d_n[1]; ++j)
      for (int i = 0; i < box3d_n[0]; ++i) {
        const auto x = box3d_at(i, j, k);
        p.add(x[0], x[1], x[2], 0, box3d_strain(x[0], x[1]), x[2] < 0.05 ? 1.0 : 2.0);
      }
  return p;
}

TempDir::TempDir() {
  std::string tmpl = (fs::temp_directory_path() / "gransph_render_test.XXXXXX").string();
  if (!::mkdtemp(tmpl.data())) throw std::runtime_error("cannot make a temp folder");
  path = tmpl;
}

TempDir::~TempDir() {
  if (std::getenv("GRANSPH_RENDER_TEST_KEEP")) {  // to look at the pictures
    std::printf("kept %s\n", path.c_str());
    return;
  }
  std::error_code ec;
  fs::remove_all(path, ec);
}

vtkSmartPointer<vtkImageData> read_png(const fs::path& png) {
  vtkNew<vtkPNGReader> reader;
  reader->SetFileName(png.c_str());
  reader->Update();
  vtkSmartPointer<vtkImageData> image = reader->GetOutput();
  return image;
}

std::array<int, 3> pixel(vtkImageData* image, double px, double py) {
  auto* p = static_cast<unsigned char*>(
      image->GetScalarPointer(static_cast<int>(std::floor(px)), static_cast<int>(std::floor(py)), 0));
  return {p[0], p[1], p[2]};
}

int distance(const std::array<int, 3>& rgb, const double colour[3]) {
  int d = 0;
  for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(rgb[k] - static_cast<int>(std::lround(colour[k] * 255))));
  return d;
}

long non_background(vtkImageData* image, int x0, int x1, int y0, int y1) {
  long n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) n += distance(pixel(image, x, y), background_rgb.data()) > 2;
  return n;
}

Options options_for(const std::filesystem::path& dir, int w, int h) {
  Options o;
  o.out_dir = dir.string();
  o.width = w;
  o.height = h;
  o.quiet = true;
  return o;
}

std::string error_of(const Options& o) {
  try {
    run(o);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace gransph::render::testing
