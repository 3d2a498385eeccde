// The pictures people put in reports: a scale bar and the bed's frame, the initial column's
// outline, the other fields (pressure, density, displacement, η), two runs side by side.
#include "scenes.hpp"

#include "colour_maps.hpp"
#include "draw_data.hpp"
#include "outline.hpp"
#include "scene.hpp"

#include <vtkCellArray.h>
#include <vtkIdList.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>

namespace fs = std::filesystem;
using namespace gransph::render;
using namespace gransph::render::testing;

namespace {

const bool display_unset = (::unsetenv("DISPLAY"), true);

// two_blocks() with per-block values of the other fields: the "low" block (x in [0.1, 0.3]) and
// the "high" one (x in [0.6, 0.8]); particles alternate low, high after the bed.
synthetic::Particles blocks_with(double p_low, double p_high, double rho_low, double rho_high, double d_low,
                                 double d_high, double eta_low, double eta_high) {
  synthetic::Particles p = two_blocks();
  for (size_t i = 0; i < p.x.size(); ++i) {
    const bool material = p.kind[i] == 0, high = material && p.x[i][0] > 0.45;
    p.pressure.push_back(!material ? 0 : high ? p_high : p_low);
    p.density.push_back(!material ? 1500 : high ? rho_high : rho_low);
    p.eta.push_back(!material ? 0 : high ? eta_high : eta_low);
    // Displacement along (0.6, 0.8): its magnitude is d.
    const double d = !material ? 0 : high ? d_high : d_low;
    p.displacement.push_back({0.6 * d, 0.8 * d, 0.0});
  }
  return p;
}

std::array<double, 3> lut_colour(ColourMap map, double min, double max, double value) {
  std::array<double, 3> c{};
  make_lookup_table(map, min, max, false)->GetColor(value, c.data());
  return c;
}

// Distance of (x, y) from the boundary of the rectangle [x0, x1] × [y0, y1].
double from_rectangle(double x, double y, double x0, double x1, double y0, double y1) {
  const double dx_out = std::max({x0 - x, 0.0, x - x1}), dy_out = std::max({y0 - y, 0.0, y - y1});
  if (dx_out > 0 || dy_out > 0) return std::hypot(dx_out, dy_out);
  return std::min({x - x0, x1 - x, y - y0, y1 - y});
}

}  // namespace

TEST_CASE("scale bars take a round length and say it in metres or millimetres", "[render][report_pictures]") {
  CHECK(scale_bar_length(0.17) == Approx(0.1));
  CHECK(scale_bar_length(0.25) == Approx(0.2));
  CHECK(scale_bar_length(0.6) == Approx(0.5));
  CHECK(scale_bar_length(0.0123) == Approx(0.01));
  CHECK(scale_bar_length(1.0) == Approx(1.0));
  CHECK(scale_bar_length(0.004) == Approx(0.002));
  CHECK(scale_bar_label(0.1) == "0.1 m");
  CHECK(scale_bar_label(0.005) == "5 mm");
  CHECK(scale_bar_label(0.0002) == "0.2 mm");
  CHECK(scale_bar_label(2.0) == "2 m");
}

TEST_CASE("the initial outline is the colour function's free surface: a block's edges, dx/2 beyond its particles",
          "[render][report_pictures]") {
  TempDir tmp;
  const fs::path vtu = tmp.path / "blocks.vtu";
  synthetic::write_vtu(vtu, two_blocks(), 0, dx);
  const DrawData frame = read_draw_data(vtu, {});
  auto lines = material_outline(frame, dx);
  // Two blocks: two closed lines.
  REQUIRE(lines->GetNumberOfCells() == 2);
  vtkCellArray* cells = lines->GetLines();
  cells->InitTraversal();
  vtkNew<vtkIdList> ids;
  while (cells->GetNextCell(ids)) {
    double first[3], last[3];
    lines->GetPoint(ids->GetId(0), first);
    lines->GetPoint(ids->GetId(ids->GetNumberOfIds() - 1), last);
    CHECK(std::hypot(first[0] - last[0], first[1] - last[1]) < 1e-12);  // closed
    double x[3];
    lines->GetPoint(ids->GetId(0), x);
    const double x0 = x[0] < 0.45 ? 0.1 : 0.6;
    double worst = 0, xmin = 1e9, xmax = -1e9, ymin = 1e9, ymax = -1e9;
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k) {
      lines->GetPoint(ids->GetId(k), x);
      worst = std::max(worst, from_rectangle(x[0], x[1], x0, x0 + 0.2, 0.0, 0.2));
      xmin = std::min(xmin, x[0]), xmax = std::max(xmax, x[0]), ymin = std::min(ymin, x[1]), ymax = std::max(ymax, x[1]);
    }
    INFO("block at x0 = " << x0);
    // Along the straight edges the ½ level of a lattice's colour function sits on the edge to
    // well under a spacing; the corners are rounded over about h = 1.2 dx, inside the block by
    // at most (√2 − 1) h ≈ 0.5 dx.
    CHECK(xmin == Approx(x0).margin(0.1 * dx));
    CHECK(xmax == Approx(x0 + 0.2).margin(0.1 * dx));
    CHECK(ymin == Approx(0.0).margin(0.1 * dx));
    CHECK(ymax == Approx(0.2).margin(0.1 * dx));
    CHECK(worst < 0.5 * dx);
  }
}

TEST_CASE("the fields pressure, density, displacement and eta (--field) colour the particles by their values",
          "[render][report_pictures]") {
  REQUIRE(display_unset);
  TempDir tmp;
  const auto p = blocks_with(1000, 3000, 1480, 1600, 0.01, 0.05, 0, 8);
  synthetic::write_series(tmp.path, "fields", {p}, 0.05, dx);
  Options o = options_for(tmp.path, 640, 360);
  o.fields = {"pressure", "density", "displacement", "eta"};
  REQUIRE(run(o) == 0);

  const View2D v = fit_view(bounds_of(p), 0.72 * dx, 640, 360);
  const auto low = v.to_pixel(0.2, 0.1), high = v.to_pixel(0.7, 0.1);
  struct Case { const char* field; ColourMap map; double min, max, low, high; };
  // Ranges: from 0 (density: from its minimum) to the sequence's maximum.
  for (const Case& c : {Case{"pressure", ColourMap::inferno, 0, 3000, 1000, 3000},
                        Case{"density", ColourMap::cividis, 1480, 1600, 1480, 1600},
                        Case{"displacement", ColourMap::magma, 0, 0.05, 0.01, 0.05},
                        Case{"eta", ColourMap::viridis, 0, 8, 0, 8}}) {
    INFO("field " << c.field);
    const fs::path png = tmp.path / "png" / c.field / (std::string("fields_") + c.field + "_000000.png");
    REQUIRE(fs::exists(png));
    auto image = read_png(png);
    CHECK(distance(pixel(image, low[0], low[1]), lut_colour(c.map, c.min, c.max, c.low).data()) <= 3);
    CHECK(distance(pixel(image, high[0], high[1]), lut_colour(c.map, c.min, c.max, c.high).data()) <= 3);
  }
}

TEST_CASE("2D pictures carry a scale bar, the bed's frame when the frame has it, and --outline the initial column",
          "[render][report_pictures]") {
  REQUIRE(display_unset);
  const int w = 960, h = 540;
  // Frame 0: both blocks; frame 1: the high block gone (its outline must stay).
  synthetic::Particles first = two_blocks(), second;
  for (size_t i = 0; i < first.x.size(); ++i)
    if (first.kind[i] != 0 || first.x[i][0] < 0.45)
      second.add(first.x[i][0], first.x[i][1], first.kind[i], first.plastic_strain[i], first.speed[i]);
  for (const bool inclined : {false, true}) {
    INFO((inclined ? "with" : "without") << " field data inclination");
    TempDir tmp;
    if (inclined) first.inclination = second.inclination = 0.0;
    synthetic::write_series(tmp.path, "gone", {first, second}, 0.05, dx);
    Options o = options_for(tmp.path, w, h);
    o.fields = {"plastic_strain"};
    o.outline = true;
    REQUIRE(run(o) == 0);
    auto image = read_png(tmp.path / "png/plastic_strain/gone_plastic_strain_000001.png");
    const View2D v = fit_view(bounds_of(first), 0.72 * dx, w, h);

    // The outline's top edge over the empty place of the high block: dashed, so some but not
    // all of the pixels along it are the outline's colour.
    int dark = 0, along = 0;
    const double y = v.to_pixel(0.7, 0.2)[1];
    for (double x = v.to_pixel(0.62, 0)[0]; x < v.to_pixel(0.78, 0)[0]; x += 1, ++along) {
      int best = 255;
      for (int dy = -1; dy <= 1; ++dy) best = std::min(best, distance(pixel(image, x, y + dy), outline_rgb.data()));
      dark += best <= 40;
    }
    INFO(dark << " of " << along << " pixels along the old top edge are the outline's");
    CHECK(dark > 0.3 * along);
    CHECK(dark < 0.85 * along);
    const auto inside = v.to_pixel(0.7, 0.1);
    CHECK(distance(pixel(image, inside[0], inside[1]), background_rgb.data()) <= 2);

    // The scale bar: the largest round length within 0.16 of the picture's width, bottom left.
    const double bar_m = scale_bar_length(0.16 * w * v.world_per_pixel), bar_px = bar_m / v.world_per_pixel;
    const double x0 = 0.04 * h, yb = 0.045 * h;
    int on_bar = 0, samples = 0;
    for (double x = x0 + 3; x < x0 + bar_px - 3; x += 2, ++samples) {
      int best = 255;
      for (int dy = -1; dy <= 1; ++dy) best = std::min(best, distance(pixel(image, x, yb + dy), std::array<double, 3>{0.12, 0.12, 0.12}.data()));
      on_bar += best <= 40;
    }
    CHECK(on_bar == samples);
    CHECK(distance(pixel(image, x0 + bar_px + 6, yb), background_rgb.data()) <= 2);

    // The bed's frame, bottom right, only when the frame carries its inclination.
    const long glyph = non_background(image, static_cast<int>(w - 0.2 * h), w, 0, static_cast<int>(0.15 * h));
    if (inclined) CHECK(glyph > 50);
    else CHECK(glyph == 0);
  }
}

TEST_CASE("a second run (--beside) is drawn to the right, at one scale and under one colour bar",
          "[render][report_pictures]") {
  REQUIRE(display_unset);
  TempDir tmp;
  const fs::path left = tmp.path / "left", right = tmp.path / "other";
  synthetic::Particles a = two_blocks(), b = two_blocks();
  for (double& e : b.plastic_strain) e *= 2;  // high block 3.0 against 1.5
  synthetic::write_series(left, "blocks", {a, a}, 0.05, dx);
  synthetic::write_series(right, "blocks", {b}, 0.05, dx);  // one frame: it ended earlier
  const int w = 1280, h = 360;
  Options o = options_for(left, w, h);
  o.fields = {"plastic_strain"};
  o.beside = right.string();
  REQUIRE(run(o) == 0);
  const fs::path dir = left / "png/plastic_strain_beside_other";
  REQUIRE(fs::exists(dir / "blocks_plastic_strain_beside_other_000000.png"));
  REQUIRE(fs::exists(dir / "blocks_plastic_strain_beside_other_000001.png"));  // B's last frame beside
  auto image = read_png(dir / "blocks_plastic_strain_beside_other_000000.png");
  int dims[3];
  image->GetDimensions(dims);
  CHECK(dims[0] == w);
  CHECK(dims[1] == h);
  // Each panel is half the width, framed alike; the colour range is shared: 0 .. 3.0.
  const View2D v = fit_view(bounds_of(a), 0.72 * dx, w / 2, h);
  const auto high = v.to_pixel(0.7, 0.1), low = v.to_pixel(0.2, 0.1);
  CHECK(distance(pixel(image, high[0], high[1]), lut_colour(ColourMap::viridis, 0, 3, 1.5).data()) <= 3);
  CHECK(distance(pixel(image, high[0] + w / 2, high[1]), lut_colour(ColourMap::viridis, 0, 3, 3.0).data()) <= 3);
  CHECK(distance(pixel(image, low[0] + w / 2, low[1]), lut_colour(ColourMap::viridis, 0, 3, 0.0).data()) <= 3);

  // A 3D run is refused by name.
  TempDir three;
  synthetic::write_series(three.path, "box", {box3d()}, 0.05, dx);
  Options o3 = options_for(left, w, h);
  o3.beside = three.path.string();
  CHECK_THROWS_WITH(run(o3), Catch::Contains("--beside") && Catch::Contains("3D"));
}
