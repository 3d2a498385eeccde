// 3D frames: detection, the oblique shaded view, --clip cuts and their errors.
#include "scenes.hpp"

#include "colour_maps.hpp"
#include "draw_data.hpp"
#include "gransph/render/render.hpp"
#include "options.hpp"  // cli/
#include "scene.hpp"
#include "view3d.hpp"

#include <catch2/catch.hpp>

#include <cstdlib>

namespace fs = std::filesystem;
using namespace gransph::render;
using namespace gransph::render::testing;

namespace {

const bool no_display = (::unsetenv("DISPLAY"), true);

std::array<double, 6> bounds3_of(const synthetic::Particles& p) {
  std::array<double, 6> b{1e300, -1e300, 1e300, -1e300, 1e300, -1e300};
  for (const auto& x : p.x)
    for (int k = 0; k < 3; ++k) b[2 * k] = std::min(b[2 * k], x[k]), b[2 * k + 1] = std::max(b[2 * k + 1], x[k]);
  return b;
}

// The sequence's plastic-strain maximum: the top of the colour range.
double max_strain(const synthetic::Particles& p) {
  double m = 0;
  for (size_t i = 0; i < p.x.size(); ++i)
    if (p.kind[i] == 0) m = std::max(m, p.plastic_strain[i]);
  return m;
}

std::array<double, 3> colour_of(ColourMap map, double max, double value) {
  auto lut = make_lookup_table(map, 0, max, false);
  std::array<double, 3> c;
  lut->GetColor(value, c.data());
  return c;
}

// Pixels of the scene area within `tol` (largest channel difference) of `colour`.
long pixels_near(vtkImageData* image, const std::array<double, 4>& area, const std::array<double, 3>& colour,
                 int tol) {
  long n = 0;
  for (int y = static_cast<int>(area[2]); y < static_cast<int>(area[3]); ++y)
    for (int x = static_cast<int>(area[0]); x < static_cast<int>(area[1]); ++x)
      n += distance(pixel(image, x, y), colour.data()) <= tol;
  return n;
}

Options parse(std::vector<std::string> args) {
  CLI::App app;
  Options o;
  gransph::cli::add_render_options(app, o);
  std::reverse(args.begin(), args.end());
  app.parse(args);
  return o;
}

}  // namespace

TEST_CASE("3D frames are told from 2D ones: field data dimension = 3 or a particle off z = 0", "[render][3d]") {
  TempDir tmp;
  auto flat = two_blocks();
  synthetic::write_vtu(tmp.path / "2d.vtu", flat, 0, dx);
  flat.dimension = 2;
  synthetic::write_vtu(tmp.path / "2d_dim2.vtu", flat, 0, dx);
  flat.dimension = 3;  // a single layer, but the solver says 3D
  synthetic::write_vtu(tmp.path / "3d_dim3_flat.vtu", flat, 0, dx);
  auto lifted = two_blocks();
  lifted.x[7][2] = 0.01;  // no dimension array, one particle off the plane
  synthetic::write_vtu(tmp.path / "3d_z.vtu", lifted, 0, dx);
  synthetic::write_vtu(tmp.path / "3d_box.vtu", box3d(), 0, dx);

  CHECK_FALSE(read_draw_data(tmp.path / "2d.vtu", {"speed"}).is_3d());
  CHECK_FALSE(read_draw_data(tmp.path / "2d_dim2.vtu", {"speed"}).is_3d());
  CHECK(read_draw_data(tmp.path / "3d_dim3_flat.vtu", {"speed"}).is_3d());
  CHECK(read_draw_data(tmp.path / "3d_z.vtu", {"speed"}).is_3d());
  const DrawData box = read_draw_data(tmp.path / "3d_box.vtu", {"speed"});
  CHECK(box.is_3d());
  CHECK(box.z_bounds[0] == Approx(0.5 * dx));
  CHECK(box.z_bounds[1] == Approx(9.5 * dx));
  CHECK(*infer_spacing(box) == Approx(dx));
}

TEST_CASE("a 3D frame renders in the oblique view: material as shaded spheres in both colour maps, bar, title",
          "[render][3d]") {
  REQUIRE(no_display);
  TempDir tmp;
  const auto p = box3d();
  synthetic::write_series(tmp.path, "box", {p, p}, 0.05, dx);
  const int w = 960, h = 540;
  REQUIRE(run(options_for(tmp.path, w, h)) == 0);

  const View3D v = view_3d(bounds3_of(p), std::nullopt, dx, w, h);
  // The camera is downslope (+x), in front (+z) and above (+y), world up upwards on the screen.
  CHECK(v.axes.towards[0] > 0.3);
  CHECK(v.axes.towards[1] > 0.3);
  CHECK(v.axes.towards[2] > 0.6);
  CHECK(v.axes.up[1] > 0.8);
  // The whole run is in the scene area.
  const auto b = bounds3_of(p);
  for (int c = 0; c < 8; ++c) {
    const auto px = v.to_pixel({b[c & 1], b[2 + ((c >> 1) & 1)], b[4 + ((c >> 2) & 1)]});
    CHECK(px[0] > v.scene_px[0]);
    CHECK(px[0] < v.scene_px[1]);
    CHECK(px[1] > v.scene_px[2]);
    CHECK(px[1] < v.scene_px[3]);
  }

  struct Case { const char* field; ColourMap map; double max; };
  for (const Case& c : {Case{"plastic_strain", ColourMap::viridis, max_strain(p)}, Case{"speed", ColourMap::plasma, 2.0}}) {
    INFO("field " << c.field);
    for (const char* frame : {"000000", "000001"})
      REQUIRE(fs::exists(tmp.path / "png" / c.field / (std::string("box_") + c.field + "_" + frame + ".png")));
    auto image = read_png(tmp.path / "png" / c.field / (std::string("box_") + c.field + "_000000.png"));
    int dims[3];
    image->GetDimensions(dims);
    REQUIRE(dims[0] == w);
    REQUIRE(dims[1] == h);

    // Both ends of the colour map are on the material (the lit side of a sphere has the map's
    // colour), and shading: darker pixels of the same hue on the spheres' far sides.
    const auto lo = colour_of(c.map, c.max, c.field == std::string("speed") ? 1.0 : 0.0);
    const auto hi = colour_of(c.map, c.max, c.max);
    CHECK(pixels_near(image, v.scene_px, lo, 6) > 200);
    CHECK(pixels_near(image, v.scene_px, hi, 6) > 200);
    const std::array<double, 3> hi_shaded{hi[0] * 0.5, hi[1] * 0.5, hi[2] * 0.5};
    CHECK(pixels_near(image, v.scene_px, hi_shaded, 12) > 20);

    // The top face's centre and the front face's centre are material, not background or bed.
    for (const auto& at : {box3d_at(15, 19, 5), box3d_at(15, 10, 9), box3d_at(29, 10, 5)}) {
      const auto px = v.to_pixel(at);
      INFO("at pixel " << px[0] << ", " << px[1]);
      CHECK(distance(pixel(image, px[0], px[1]), background_rgb.data()) > 30);
    }
    // The bed shows faintly beyond the material's downslope end: light grey, not white.
    const auto bed = v.to_pixel({0.33, -0.005, 0.05});
    const auto bed_rgb = pixel(image, bed[0], bed[1]);
    INFO("bed pixel " << bed_rgb[0] << " " << bed_rgb[1] << " " << bed_rgb[2]);
    CHECK(distance(bed_rgb, background_rgb.data()) > 8);
    CHECK(distance(bed_rgb, background_rgb.data()) < 120);
    CHECK(std::abs(bed_rgb[0] - bed_rgb[2]) <= 2);  // grey
    // Background in the scene area's corners; bar and title drawn.
    CHECK(distance(pixel(image, v.scene_px[0] + 2, v.scene_px[3] - 2), background_rgb.data()) <= 2);
    CHECK(distance(pixel(image, v.scene_px[1] - 2, v.scene_px[2] + 2), background_rgb.data()) <= 2);
    CHECK(non_background(image, w / 4, 3 * w / 4, 0, static_cast<int>(0.16 * h)) > w * h / 100);
    CHECK(non_background(image, 0, w / 2, static_cast<int>(0.92 * h), h) > w * h / 1000);
  }
}

TEST_CASE("a cut (--clip z=0.05) keeps the z <= 0.05 half and shows the slip band on the cut face", "[render][3d][clip]") {
  REQUIRE(no_display);
  TempDir tmp;
  const auto p = box3d();
  synthetic::write_series(tmp.path, "box", {p}, 0.05, dx);
  const int w = 960, h = 540;
  Options o = options_for(tmp.path, w, h);
  o.clip = Clip{'z', 0.05};
  REQUIRE(run(o) == 0);
  CHECK_FALSE(fs::exists(tmp.path / "png/plastic_strain"));  // the cut's pictures have their own folder

  const View3D v = view_3d(bounds3_of(p), o.clip, dx, w, h);
  const double top = max_strain(p);
  REQUIRE(top > 1.4);
  const int front = 4;  // the layer just below the plane, z = 0.045
  auto strain = read_png(tmp.path / "png/plastic_strain_clip_z0.05/box_plastic_strain_clip_z0.05_000000.png");
  auto speed = read_png(tmp.path / "png/speed_clip_z0.05/box_speed_clip_z0.05_000000.png");
  REQUIRE(strain);
  REQUIRE(speed);
  // Square-on: each front particle's centre shows its own colour, exactly as in 2D.
  int on_band = 0;
  for (int j = 0; j < box3d_n[1]; j += 3)
    for (int i = 0; i < box3d_n[0]; i += 3) {
      const auto x = box3d_at(i, j, front);
      const auto px = v.to_pixel(x);
      INFO("particle " << i << ", " << j << " at pixel " << px[0] << ", " << px[1]);
      CHECK(distance(pixel(strain, px[0], px[1]), colour_of(ColourMap::viridis, top, box3d_strain(x[0], x[1])).data()) <= 3);
      // The kept half is the z < 0.05 one (speed 1.0), never the other (2.0).
      CHECK(distance(pixel(speed, px[0], px[1]), colour_of(ColourMap::plasma, 2.0, 1.0).data()) <= 3);
      on_band += box3d_strain(x[0], x[1]) > 1.0;
    }
  CHECK(on_band >= 3);
  // The band, end to end: the top colour along the diagonal, the bottom colour off it.
  const auto hi = colour_of(ColourMap::viridis, top, top), lo = colour_of(ColourMap::viridis, top, 0);
  CHECK(pixels_near(strain, v.scene_px, hi, 3) > 500);
  CHECK(pixels_near(strain, v.scene_px, lo, 3) > 5000);
  // Only x-y framing: the box fills the scene area's height (no oblique slant, no z extent).
  const auto bed_px = v.to_pixel({0.15, -0.02, 0.05}), top_px = v.to_pixel({0.15, 0.2, 0.05});
  CHECK(top_px[1] - bed_px[1] > 0.7 * (v.scene_px[3] - v.scene_px[2]));
}

TEST_CASE("a cut across the flow (--clip x=) is seen from downslope (z right to left), a cut along the bed (--clip y=) from above", "[render][3d][clip]") {
  REQUIRE(no_display);
  TempDir tmp;
  const auto p = box3d();
  synthetic::write_series(tmp.path, "box", {p}, 0.05, dx);
  const double top = max_strain(p);
  SECTION("x = 0.15: the band crosses the face at y = 0.1") {
    Options o = options_for(tmp.path, 640, 360);
    o.clip = Clip{'x', 0.15};
    REQUIRE(run(o) == 0);
    const View3D v = view_3d(bounds3_of(p), o.clip, dx, 640, 360);
    auto strain = read_png(tmp.path / "png/plastic_strain_clip_x0.15/box_plastic_strain_clip_x0.15_000000.png");
    auto speed = read_png(tmp.path / "png/speed_clip_x0.15/box_speed_clip_x0.15_000000.png");
    const auto near_z0 = v.to_pixel(box3d_at(14, 5, 1)), near_z1 = v.to_pixel(box3d_at(14, 5, 8));
    CHECK(near_z0[0] > near_z1[0]);  // looking upslope: +z is to the left
    CHECK(distance(pixel(speed, near_z0[0], near_z0[1]), colour_of(ColourMap::plasma, 2.0, 1.0).data()) <= 3);
    CHECK(distance(pixel(speed, near_z1[0], near_z1[1]), colour_of(ColourMap::plasma, 2.0, 2.0).data()) <= 3);
    for (int j : {0, 10, 19}) {
      const auto x = box3d_at(14, j, 5);
      const auto px = v.to_pixel(x);
      CHECK(distance(pixel(strain, px[0], px[1]), colour_of(ColourMap::viridis, top, box3d_strain(x[0], x[1])).data()) <= 3);
    }
  }
  SECTION("y = 0.1: from above, the band crosses the face at x = 0.15") {
    Options o = options_for(tmp.path, 640, 360);
    o.clip = Clip{'y', 0.1};
    REQUIRE(run(o) == 0);
    const View3D v = view_3d(bounds3_of(p), o.clip, dx, 640, 360);
    auto strain = read_png(tmp.path / "png/plastic_strain_clip_y0.1/box_plastic_strain_clip_y0.1_000000.png");
    const auto front = v.to_pixel(box3d_at(5, 9, 9)), back = v.to_pixel(box3d_at(5, 9, 0));
    CHECK(front[1] < back[1]);  // from above: the channel's front side at the bottom
    for (int i : {0, 15, 29}) {
      const auto x = box3d_at(i, 9, 5);
      const auto px = v.to_pixel(x);
      CHECK(distance(pixel(strain, px[0], px[1]), colour_of(ColourMap::viridis, top, box3d_strain(x[0], x[1])).data()) <= 3);
    }
  }
}

TEST_CASE("bad --clip values are refused naming the option and what it takes", "[render][3d][clip][options]") {
  TempDir tmp;
  const std::string dir = tmp.path.string();
  const Options ok = parse({dir, "--clip", "y=-0.25"});
  REQUIRE(ok.clip);
  CHECK(ok.clip->axis == 'y');
  CHECK(ok.clip->value == -0.25);
  for (const char* bad : {"w=1", "z=abc", "z", "z=", "=0.1", "xy=0.1", "z=0.1m", "z=nan"}) {
    INFO("--clip " << bad);
    try {
      parse({dir, "--clip", bad});
      FAIL("accepted");
    } catch (const CLI::ValidationError& e) {
      const std::string what = e.what();
      CHECK_THAT(what, Catch::Contains("--clip") && Catch::Contains("AXIS=VALUE") &&
                           Catch::Contains("x, y or z") && Catch::Contains(bad));
    }
  }

  // At run time: a 2D run, a plane that misses the material.
  synthetic::write_series(tmp.path / "flat", "flat", {two_blocks()}, 0.05, dx);
  Options o = options_for(tmp.path / "flat", 320, 180);
  o.clip = Clip{'z', 0.05};
  CHECK_THAT(error_of(o), Catch::Contains("--clip z=0.05") && Catch::Contains("2D run") && Catch::Contains("3D runs only"));
  synthetic::write_series(tmp.path / "box", "box", {box3d()}, 0.05, dx);
  o = options_for(tmp.path / "box", 320, 180);
  o.clip = Clip{'z', 0.5};
  CHECK_THAT(error_of(o), Catch::Contains("--clip z=0.5") && Catch::Contains("misses the material") &&
                              Catch::Contains("0.005 .. 0.095"));
  CHECK_FALSE(fs::exists(tmp.path / "box/png/plastic_strain_clip_z0.5/box_plastic_strain_clip_z0.5_000000.png"));
}
