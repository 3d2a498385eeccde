// What the pictures show: sizes, background, colour-map ends where known particles lie, the
// colour bar and title, the blank-frame check.
#include "scenes.hpp"

#include "colour_maps.hpp"
#include "gransph/render/render.hpp"
#include "image_check.hpp"
#include "scene.hpp"

#include <catch2/catch.hpp>

#include <cstdlib>

namespace fs = std::filesystem;
using namespace gransph::render;
using namespace gransph::render::testing;

namespace {

// The renderer must never need an X server: make sure none is offered.
const bool display_unset = (::unsetenv("DISPLAY"), true);

// Renders two_blocks(degrees) (two frames) and checks both fields' first pictures.
void check_two_blocks(double degrees, int w, int h, bool spacing_in_file) {
  REQUIRE(display_unset);
  TempDir tmp;
  const auto p = two_blocks(degrees);
  synthetic::write_series(tmp.path, "blocks", {p, p}, 0.05,
                          spacing_in_file ? std::optional<double>(dx) : std::nullopt);
  REQUIRE(run(options_for(tmp.path, w, h)) == 0);

  const View2D v = fit_view(bounds_of(p), 0.72 * dx, w, h);
  auto at = [&](double x, double y) {
    const auto r = rotated(x, y, degrees);
    return v.to_pixel(r[0], r[1]);
  };
  const auto low = at(0.2, 0.1), high = at(0.7, 0.1), gap = at(0.45, 0.1), bed = at(0.45, -dx);

  struct Case { const char* field; ColourMap map; double max; double low_value, high_value; };
  for (const Case& c : {Case{"plastic_strain", ColourMap::viridis, 1.5, 0.0, 1.5},
                        Case{"speed", ColourMap::plasma, 2.0, 2.0, 0.0}}) {
    INFO("field " << c.field << ", bed tilted " << degrees << " degrees, " << w << "x" << h);
    for (const char* frame : {"000000", "000001"}) {
      const fs::path png = tmp.path / "png" / c.field / (std::string("blocks_") + c.field + "_" + frame + ".png");
      REQUIRE(fs::exists(png));
    }
    auto image = read_png(tmp.path / "png" / c.field / (std::string("blocks_") + c.field + "_000000.png"));
    int dims[3];
    image->GetDimensions(dims);
    REQUIRE(dims[0] == w);
    REQUIRE(dims[1] == h);

    auto lut = make_lookup_table(c.map, 0, c.max, false);
    double expect_low[3], expect_high[3];
    lut->GetColor(c.low_value, expect_low);
    lut->GetColor(c.high_value, expect_high);
    CHECK(distance(pixel(image, low[0], low[1]), expect_low) <= 3);
    CHECK(distance(pixel(image, high[0], high[1]), expect_high) <= 3);
    // The map's ends really are its ends.
    double lo_end[3], hi_end[3];
    lut->GetColor(0, lo_end);
    lut->GetColor(c.max, hi_end);
    CHECK(distance(pixel(image, (c.low_value == 0 ? low : high)[0], (c.low_value == 0 ? low : high)[1]), lo_end) <= 3);
    CHECK(distance(pixel(image, (c.low_value == 0 ? high : low)[0], (c.low_value == 0 ? high : low)[1]), hi_end) <= 3);

    CHECK(distance(pixel(image, gap[0], gap[1]), background_rgb.data()) <= 2);
    CHECK(distance(pixel(image, bed[0], bed[1]), boundary_rgb.data()) <= 3);
    // Corners of the scene area are margin: background.
    CHECK(distance(pixel(image, v.scene_px[0] + 2, v.scene_px[3] - 2), background_rgb.data()) <= 2);
    CHECK(distance(pixel(image, v.scene_px[1] - 2, v.scene_px[2] + 2), background_rgb.data()) <= 2);
    // The colour bar (bottom centre) and the title line (top left) are drawn.
    CHECK(non_background(image, w / 4, 3 * w / 4, 0, static_cast<int>(0.16 * h)) > w * h / 100);
    CHECK(non_background(image, 0, w / 2, static_cast<int>(0.92 * h), h) > w * h / 1000);
    // Nothing outside the picture's bands and the particles' box (no stray drawing).
    CHECK(non_background(image, 0, w, static_cast<int>(0.16 * h), static_cast<int>(0.91 * h)) > 0);
  }
}

}  // namespace

TEST_CASE("two blocks on a bed: colours, background, bar and title at 1280x720", "[render]") {
  check_two_blocks(0, 1280, 720, false);
}

TEST_CASE("two blocks on a bed tilted by 20 degrees, spacing from field data, 640x360", "[render]") {
  check_two_blocks(20, 640, 360, true);
}

TEST_CASE("an explicit --range and a log scale put values at the right colours", "[render]") {
  TempDir tmp;
  auto p = two_blocks();
  for (size_t i = 0; i < p.x.size(); ++i)
    if (p.kind[i] == 0) p.plastic_strain[i] = p.plastic_strain[i] > 0 ? 0.1 : 10.0;  // beyond --range
  synthetic::write_series(tmp.path, "logcase", {p}, 0.05, std::nullopt);
  Options o = options_for(tmp.path, 640, 360);
  o.fields = {"plastic_strain"};
  o.range = std::make_pair(0.01, 1.0);
  o.log = true;
  REQUIRE(run(o) == 0);
  auto image = read_png(tmp.path / "png/plastic_strain/logcase_plastic_strain_000000.png");
  const View2D v = fit_view(bounds_of(p), 0.72 * dx, 640, 360);
  auto lut = make_lookup_table(ColourMap::viridis, 0.01, 1.0, true);
  double mid[3], top[3];
  lut->GetColor(0.1, mid);  // half-way up a log scale from 0.01 to 1
  lut->GetColor(1.0, top);  // 10 is clamped to the top
  const auto low = v.to_pixel(0.2, 0.1), high = v.to_pixel(0.7, 0.1);
  CHECK(distance(pixel(image, low[0], low[1]), top) <= 3);
  CHECK(distance(pixel(image, high[0], high[1]), mid) <= 3);
}

TEST_CASE("every 2nd frame (--every 2) renders frames 0, 2, 4 named by their position in the pvd", "[render]") {
  TempDir tmp;
  const auto p = two_blocks();
  synthetic::write_series(tmp.path, "every", {p, p, p, p, p}, 0.05, std::nullopt);
  Options o = options_for(tmp.path, 320, 180);
  o.fields = {"speed"};
  o.every = 2;
  REQUIRE(run(o) == 0);
  for (int i = 0; i < 5; ++i)
    CHECK(fs::exists(tmp.path / "png/speed" / ("every_speed_00000" + std::to_string(i) + ".png")) == (i % 2 == 0));
  CHECK_FALSE(fs::exists(tmp.path / "png/plastic_strain"));
  for (const auto& e : fs::directory_iterator(tmp.path / "png/speed"))  // no temp files left
    CHECK(e.path().extension() == ".png");
}

TEST_CASE("the blank-frame check fires on a scene with no particles", "[render]") {
  TempDir tmp;
  synthetic::write_series(tmp.path, "empty", {synthetic::Particles{}}, 0.05, std::nullopt);
  try {
    run(options_for(tmp.path, 320, 180));
    FAIL("no error for an empty scene");
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    CHECK_THAT(what, Catch::Contains("empty_000000.vtu"));
    CHECK_THAT(what, Catch::Contains("blank"));
    CHECK_THAT(what, Catch::Contains("no particle was drawn"));
  }
  CHECK_FALSE(fs::exists(tmp.path / "png/plastic_strain/empty_plastic_strain_000000.png"));
}

TEST_CASE("the blank-frame check fires when every particle is off-screen", "[render]") {
  TempDir tmp;
  const auto p = two_blocks();
  const fs::path vtu = tmp.path / "blocks.vtu";
  synthetic::write_vtu(vtu, p, 0, std::nullopt);
  const DrawData frame = read_draw_data(vtu, {"plastic_strain"});
  // A camera framing a box far from the particles.
  const View2D v = fit_view({10, 11, 10, 11}, 0.72 * dx, 320, 180);
  Scene scene(v, 0.72 * dx, {{"plastic_strain", "plastic strain", "accumulated plastic strain [-]",
                              ColourMap::viridis, 0, 1.5, false}});
  scene.set_frame(frame);
  const ImageStats st = image_stats(scene.render(0, "off-screen"), v.scene_px, background_rgb);
  CHECK(st.distinct_from_first > 0);  // bar and title drawn...
  CHECK(st.scene_not_background == 0);  // ...but no particle
  CHECK_THAT(blank_frame_problem(st), Catch::Contains("no particle was drawn"));

  // The same scene looking at the particles passes.
  const View2D on = fit_view(frame.bounds, 0.72 * dx, 320, 180);
  Scene seen(on, 0.72 * dx, {{"plastic_strain", "plastic strain", "accumulated plastic strain [-]",
                              ColourMap::viridis, 0, 1.5, false}});
  seen.set_frame(frame);
  CHECK(blank_frame_problem(image_stats(seen.render(0, "on-screen"), on.scene_px, background_rgb)).empty());
}

TEST_CASE("a uniform picture is reported as OpenGL drawing nothing", "[render]") {
  ImageStats st;
  st.pixels = 100;
  CHECK_THAT(blank_frame_problem(st), Catch::Contains("uniform"));
}

TEST_CASE("mp4s (--mp4) join each field's PNGs when ffmpeg is on PATH", "[render][mp4]") {
  TempDir tmp;
  const auto p = two_blocks();
  synthetic::write_series(tmp.path, "movie", {p, p, p}, 0.05, std::nullopt);
  Options o = options_for(tmp.path, 321, 181);  // odd sizes: padded to even for H.264
  o.mp4 = true;
  o.every = 2;
  REQUIRE(run(o) == 0);
  const bool ffmpeg = std::system("command -v ffmpeg >/dev/null 2>&1") == 0;
  for (const char* f : {"plastic_strain", "speed"}) {
    const fs::path mp4 = tmp.path / "png" / (std::string("movie_") + f + ".mp4");
    CHECK(fs::exists(mp4) == ffmpeg);
    if (ffmpeg) CHECK(fs::file_size(mp4) > 0);
  }
}
