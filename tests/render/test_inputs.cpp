// Bad input reaches the user as one clear line naming the file.
#include "scenes.hpp"

#include "draw_data.hpp"
#include "gransph/render/render.hpp"
#include "analysis/pvd.hpp"

#include <catch2/catch.hpp>

#include <fstream>

namespace fs = std::filesystem;
using namespace gransph::render;
using namespace gransph::analysis;
using namespace gransph::render::testing;

namespace {

std::string error_of(const fs::path& dir) {
  Options o;
  o.out_dir = dir.string();
  o.width = 320;
  o.height = 180;
  o.quiet = true;
  try {
    run(o);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no error)";
}

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

}  // namespace

TEST_CASE("the pvd is parsed: frames, times and paths relative to its folder", "[render][input]") {
  TempDir tmp;
  write_text(tmp.path / "run.pvd",
             "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n"
             "<DataSet timestep=\"0\" group=\"\" part=\"0\" file=\"frames/run_000000.vtu\"/>\n"
             "<DataSet timestep=\"0.05\" group=\"\" part=\"0\" file=\"frames/run_000001.vtu\"/>\n"
             "</Collection>\n</VTKFile>\n");
  const Pvd pvd = read_pvd(tmp.path / "run.pvd");
  CHECK(pvd.case_name == "run");
  REQUIRE(pvd.frames.size() == 2);
  CHECK(pvd.frames[1].timestep == Approx(0.05));
  CHECK(pvd.frames[1].file == tmp.path / "frames/run_000001.vtu");
}

TEST_CASE("a malformed pvd gives an error naming it", "[render][input]") {
  TempDir tmp;
  SECTION("not well-formed XML") {
    write_text(tmp.path / "bad.pvd",
               "<VTKFile type=\"Collection\"><Collection><DataSet timestep=\"0\" file=\"a.vtu\">\n");
  }
  SECTION("not a collection") {
    write_text(tmp.path / "bad.pvd", "<VTKFile type=\"UnstructuredGrid\"></VTKFile>");
  }
  SECTION("a DataSet without a file") {
    write_text(tmp.path / "bad.pvd",
               "<VTKFile type=\"Collection\"><Collection><DataSet timestep=\"0\"/></Collection></VTKFile>");
  }
  SECTION("no frames") {
    write_text(tmp.path / "bad.pvd", "<VTKFile type=\"Collection\"><Collection/></VTKFile>");
  }
  const std::string what = error_of(tmp.path);
  INFO(what);
  CHECK_THAT(what, Catch::Contains("bad.pvd"));
  CHECK(what.find('\n') == std::string::npos);
}

TEST_CASE("a folder without a pvd is named in the error", "[render][input]") {
  TempDir tmp;
  CHECK_THAT(error_of(tmp.path), Catch::Contains("no .pvd file") && Catch::Contains(tmp.path.string()));
}

TEST_CASE("a missing VTU gives an error naming it", "[render][input]") {
  TempDir tmp;
  synthetic::write_series(tmp.path, "gone", {two_blocks(), two_blocks()}, 0.05, std::nullopt);
  fs::remove(tmp.path / "frames/gone_000001.vtu");
  const std::string what = error_of(tmp.path);
  CHECK_THAT(what, Catch::Contains("gone_000001.vtu") && Catch::Contains("no such VTU"));
}

TEST_CASE("a corrupt VTU gives an error naming it", "[render][input]") {
  TempDir tmp;
  synthetic::write_series(tmp.path, "bad", {two_blocks(), two_blocks()}, 0.05, std::nullopt);
  const fs::path vtu = tmp.path / "frames/bad_000001.vtu";
  SECTION("truncated") { fs::resize_file(vtu, fs::file_size(vtu) / 2); }
  SECTION("not XML at all") { write_text(vtu, "this is not a VTU file\n"); }
  SECTION("damaged compressed data") {
    std::fstream f(vtu, std::ios::in | std::ios::out | std::ios::binary);
    std::string s((std::istreambuf_iterator<char>(f)), {});
    const auto start = s.find("<AppendedData encoding=\"raw\">");
    REQUIRE(start != std::string::npos);
    // Some bytes in the middle of the compressed arrays (headers left alone).
    const size_t middle = start + (s.size() - start) / 2;
    for (size_t i = middle; i < middle + 64; ++i) s[i] = static_cast<char>(s[i] ^ 0x5A);
    f.seekp(0);
    f.write(s.data(), static_cast<std::streamsize>(s.size()));
  }
  const std::string what = error_of(tmp.path);
  INFO(what);
  CHECK_THAT(what, Catch::Contains("bad_000001.vtu"));
  CHECK(what.find('\n') == std::string::npos);
}

TEST_CASE("a VTU without the field asked for names the file and the array", "[render][input]") {
  TempDir tmp;
  const fs::path vtu = tmp.path / "noarray.vtu";
  synthetic::write_vtu(vtu, two_blocks(), 0, std::nullopt);
  CHECK_THROWS_WITH(read_draw_data(vtu, {"no_such_array"}),
                    Catch::Contains("noarray.vtu") && Catch::Contains("'no_such_array'"));
}

TEST_CASE("the particle spacing is inferred from the bed lattice or read from field data", "[render][input]") {
  TempDir tmp;
  const fs::path a = tmp.path / "a.vtu", b = tmp.path / "b.vtu";
  synthetic::write_vtu(a, two_blocks(20), 0, std::nullopt);
  synthetic::write_vtu(b, two_blocks(), 0, 0.0123);
  CHECK(*infer_spacing(read_draw_data(a, {"speed"})) == Approx(dx).epsilon(1e-4));
  CHECK(*infer_spacing(read_draw_data(b, {"speed"})) == Approx(0.0123));
}
