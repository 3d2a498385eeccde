// gransph_render_bench: how long the renderer takes on a 20-frame series of 50 000 particles at
// 1280x720 (a benchmark, not a test). Prints seconds per PNG with and without start-up, the
// series total, and where a frame's time goes.
#include "gransph/render/render.hpp"
#include "synthetic_series.hpp"

#include "draw_data.hpp"
#include "png_file.hpp"
#include "scene.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>

namespace fs = std::filesystem;
using namespace gransph::render;

namespace {

double now() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

// A collapsing column on a bed: 45 000 material + 5 000 boundary particles; frame f of n.
synthetic::Particles column(int f, int n) {
  const double dx = 0.002, s = f / double(n - 1);
  synthetic::Particles p;
  for (int layer = 0; layer < 3; ++layer)
    for (int i = 0; i < 1667 && p.x.size() < 5000; ++i) p.add(i * dx, -(layer + 0.5) * dx, 1, 0, 0);
  for (int j = 0; j < 225; ++j)
    for (int i = 0; i < 200; ++i) {
      const double x0 = (i + 0.5) * dx, y0 = (j + 0.5) * dx, h = y0 / (225 * dx);
      const double x = x0 * (1 + 3 * s * h), y = y0 * (1 - 0.6 * s * h);  // spreads and slumps
      p.add(x, y, 0, 2.0 * s * h * h * (1 + 0.5 * std::sin(40 * x0)), 1.5 * s * (1 - s) * 4 * h);
    }
  return p;
}

double time_run(const fs::path& dir, std::vector<std::string> fields) {
  Options o;
  o.out_dir = dir.string();
  o.fields = std::move(fields);
  o.quiet = true;
  const double t0 = now();
  run(o);
  return now() - t0;
}

}  // namespace

// Usage: gransph_render_bench [KEEP_DIR]  (KEEP_DIR: write the series there and keep it)
int main(int argc, char** argv) {
  char tmpl[] = "/tmp/gransph_render_bench.XXXXXX";
  const bool keep = argc > 1;
  if (!keep && !::mkdtemp(tmpl)) return 1;
  const fs::path root(keep ? argv[1] : tmpl), series = root / "series", single = root / "single";
  const int frames = 20;
  std::vector<synthetic::Particles> all;
  for (int f = 0; f < frames; ++f) all.push_back(column(f, frames));
  const double tw = now();
  synthetic::write_series(series, "bench", all, 0.05, std::nullopt);
  synthetic::write_series(single, "bench", {all.back()}, 0.05, std::nullopt);
  fmt::print("wrote {} frames of {} particles in {:.2f} s ({})\n", frames, all[0].x.size(), now() - tw,
             series.string());

  // End to end through run(): one frame (start-up + 1 PNG) and the whole series.
  for (auto fields : {std::vector<std::string>{"plastic_strain"}, std::vector<std::string>{"plastic_strain", "speed"}}) {
    const double one = time_run(single, fields);
    const double whole = time_run(series, fields);
    const int pngs = frames * static_cast<int>(fields.size());
    fmt::print("\n{} field(s), {} PNGs at 1280x720:\n", fields.size(), pngs);
    fmt::print("  series total                      {:6.2f} s\n", whole);
    fmt::print("  per PNG, start-up included        {:6.3f} s\n", whole / pngs);
    fmt::print("  per PNG, start-up excluded        {:6.3f} s   ((series - one-frame run) / {})\n",
               (whole - one) / (pngs - fields.size()), pngs - fields.size());
    fmt::print("  one-frame run (start-up + 1 frame){:6.2f} s\n", one);
  }

  // Where a steady-state frame goes.
  const std::vector<std::string> fields{"plastic_strain"};
  DrawData f0 = read_draw_data(series / "frames" / "bench_000000.vtu", fields);
  const double r = 0.72 * *infer_spacing(f0);
  View2D view = fit_view({0, 1.6, -0.006, 0.45}, r, 1280, 720);
  const double ts = now();
  Scene scene(view, r, {{"plastic_strain", "plastic strain", "accumulated plastic strain [-]",
                         ColourMap::viridis, 0, 2, false}});
  const double t_scene = now() - ts;
  double t_read = 0, t_render = 0, t_first = 0;
  std::vector<double> t_png(10, 0.0);
  for (int k = 0; k < frames; ++k) {
    double t0 = now();
    DrawData f = read_draw_data(series / "frames" / fmt::format("bench_{:06d}.vtu", k), fields);
    double t1 = now();
    scene.set_frame(f);
    vtkImageData* image = scene.render(0, fmt::format("bench     plastic strain     t = {:.2f} s", 0.05 * k));
    double t2 = now();
    (k == 0 ? t_first : t_render) += t2 - t1;
    t_read += t1 - t0;
    for (int level : {1, 4, 6})
      if (k < 5) {
        double t3 = now();
        write_png(image, root / fmt::format("level{}.png", level), level);
        t_png[level] += (now() - t3) / 5;
      }
  }
  fmt::print("\nsteady-state breakdown (plastic strain):\n");
  fmt::print("  context + scene set-up            {:6.3f} s\n", t_scene);
  fmt::print("  first render (shader compile)     {:6.3f} s\n", t_first);
  fmt::print("  read VTU (needed arrays only)     {:6.3f} s/frame\n", t_read / frames);
  fmt::print("  render + read back                {:6.3f} s/frame\n", t_render / (frames - 1));
  for (int level : {1, 4, 6})
    fmt::print("  PNG write, zlib level {}           {:6.3f} s/frame ({} kB)\n", level, t_png[level],
               fs::file_size(root / fmt::format("level{}.png", level)) / 1024);
  if (!keep) fs::remove_all(root);
  return 0;
}
