// The render flags (cli/render_options.cpp): parsing and validation.
#include "scenes.hpp"

#include "gransph/render/render.hpp"
#include "options.hpp"  // cli/

#include <catch2/catch.hpp>

#include <fstream>

using namespace gransph::render;
using namespace gransph::render::testing;

namespace {

Options parse(std::vector<std::string> args) {
  CLI::App app;
  Options o;
  gransph::cli::add_render_options(app, o);
  std::reverse(args.begin(), args.end());  // CLI11 takes a reversed vector
  app.parse(args);
  return o;
}

}  // namespace

TEST_CASE("render flags parse into Options", "[render][options]") {
  TempDir tmp;
  const std::string dir = tmp.path.string();
  const Options d = parse({dir});
  CHECK(d.out_dir == dir);
  CHECK(d.fields == std::vector<std::string>{"plastic_strain", "speed"});
  CHECK(d.width == 1280);
  CHECK(d.height == 720);
  CHECK_FALSE(d.range);

  const Options o = parse({dir, "--field", "speed", "--size", "640x360", "--range", "0:2.5", "--log",
                           "--every", "3", "--mp4"});
  CHECK(o.fields == std::vector<std::string>{"speed"});
  CHECK(o.width == 640);
  CHECK(o.height == 360);
  REQUIRE(o.range);
  CHECK(o.range->first == 0);
  CHECK(o.range->second == 2.5);
  CHECK(o.log);
  CHECK(o.every == 3);
  CHECK(o.mp4);
  CHECK(parse({dir, "--field", "all"}).fields ==
        std::vector<std::string>{"plastic_strain", "speed", "pressure", "density", "displacement", "eta"});
  CHECK(parse({dir, "--field", "eta", "--field", "pressure"}).fields == std::vector<std::string>{"eta", "pressure"});
  const Options extras = parse({dir, "--outline", "--beside", dir});
  CHECK(extras.outline);
  CHECK(extras.beside == dir);
}

TEST_CASE("bad render flags are refused with a clear message", "[render][options]") {
  TempDir tmp;
  const std::string dir = tmp.path.string();
  CHECK_THROWS_AS(parse({}), CLI::RequiredError);
  CHECK_THROWS_AS(parse({(tmp.path / "nope").string()}), CLI::ValidationError);
  CHECK_THROWS_AS(parse({dir, "--field", "stress"}), CLI::ValidationError);
  CHECK_THROWS_AS(parse({dir, "--beside", (tmp.path / "nope").string()}), CLI::ValidationError);
  CHECK_THROWS_WITH(parse({dir, "--size", "640by360"}), Catch::Contains("WIDTHxHEIGHT"));
  CHECK_THROWS_WITH(parse({dir, "--size", "10x10"}), Catch::Contains("outside"));
  CHECK_THROWS_WITH(parse({dir, "--range", "2"}), Catch::Contains("MIN:MAX"));
  CHECK_THROWS_WITH(parse({dir, "--range", "3:1"}), Catch::Contains("below"));
  CHECK_THROWS_AS(parse({dir, "--every", "0"}), CLI::ValidationError);

  Options o;
  o.out_dir = dir;
  o.log = true;
  o.range = std::make_pair(0.0, 1.0);
  CHECK_THROWS_WITH(run(o), Catch::Contains("MIN > 0"));
}

TEST_CASE("the map flags (--map, --dem) parse, and refuse the frames' flags", "[render][options][maps]") {
  TempDir tmp;
  const std::string dir = tmp.path.string();
  const std::string dem = (tmp.path / "dem.tif").string();
  std::ofstream(dem) << "x";
  CHECK(parse({dir}).maps.empty());
  const Options o = parse({dir, "--map", "deposit_depth", "--dem", dem, "--size", "900x500", "--range", "0:2.5"});
  CHECK(o.maps == std::vector<std::string>{"deposit_depth"});
  CHECK(o.dem == dem);
  CHECK(parse({dir, "--map", "all"}).maps ==
        std::vector<std::string>{"max_flow_height", "max_speed", "deposit_depth", "arrival_time"});
  CHECK_THROWS_AS(parse({dir, "--map", "depth"}), CLI::ValidationError);
  CHECK_THROWS_AS(parse({dir, "--map", "deposit_depth", "--field", "speed"}), CLI::ExcludesError);
  CHECK_THROWS_AS(parse({dir, "--map", "deposit_depth", "--slip"}), CLI::ExcludesError);
  CHECK_THROWS_AS(parse({dir, "--dem", dem}), CLI::RequiresError);
  CHECK_THROWS_AS(parse({dir, "--map", "deposit_depth", "--dem", dir + "/nope.tif"}), CLI::ValidationError);
}
