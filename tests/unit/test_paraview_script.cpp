// The ParaView script beside every run: the run's numbers in it, written whole, valid Python, the
// same wherever the run is. (That it runs in pvpython: the `paraview` test.)
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "case/case.hpp"
#include "core/error.hpp"
#include "io/paraview_script.hpp"

using namespace gransph;
namespace fs = std::filesystem;

namespace {
const std::string minimal = R"(
[case]
name = "pv_case"
[material]
density = 2650.0
youngs_modulus = 0.84e6
poisson_ratio = 0.3
friction_angle = 19.8
[column]
width = 0.2
height = 0.1
[bed]
length = 0.5
[numerics]
particle_spacing = 0.0025
)";

std::string read(const fs::path& f) {
  std::ifstream in(f);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path fresh_folder(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
}  // namespace

TEST_CASE("the ParaView script names the run's files, spacing and dimension", "[paraview]") {
  const Case c = load_case_from_string(minimal, "cases/pv.toml");
  const std::string s = paraview_script(c);
  CHECK(s.find("from paraview.simple import *") != std::string::npos);
  CHECK(s.find("NAME = \"pv_case\"") != std::string::npos);
  CHECK(s.find("SPACING = 0.0025  # numerics.particle_spacing [m]") != std::string::npos);
  CHECK(s.find("DIMENSION = 2") != std::string::npos);
  CHECK(s.find("pvpython pv_case_paraview.py --screenshot") != std::string::npos);
  CHECK(s.find("\"Point Gaussian\"") != std::string::npos);
  CHECK(s.find("GaussianRadius = SPACING / 2") != std::string::npos);
  CHECK(s.find("UseLogScale = 1") != std::string::npos);
  CHECK(s.find("NAME + \"_slip.pvd\"") != std::string::npos);
  CHECK(s.find("__file__") != std::string::npos);
  const Case c3 = load_case_from_string(minimal, "cases/pv.toml",
                                        {{"case.dimension", "3"}, {"column.depth", "0.05"}});
  CHECK(paraview_script(c3).find("DIMENSION = 3") != std::string::npos);
}

TEST_CASE("the ParaView script is written whole, beside the run", "[paraview]") {
  const Case c = load_case_from_string(minimal, "cases/pv.toml");
  const fs::path dir = fresh_folder("gransph_paraview_script");
  write_paraview_script(c, dir);
  CHECK(paraview_script_path(dir, "pv_case") == dir / "pv_case_paraview.py");
  CHECK(read(dir / "pv_case_paraview.py") == paraview_script(c));  // nothing of the folder in it
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    ++files;
    CHECK(e.path().filename() == "pv_case_paraview.py");
  }
  CHECK(files == 1);  // no temporary left
  try {
    write_paraview_script(c, dir / "gone");
    FAIL("no error");
  } catch (const Error& e) {
    CHECK(std::string(e.what()).find("gone/pv_case_paraview.py") != std::string::npos);
  }
  fs::remove_all(dir);
}

TEST_CASE("the ParaView script is valid Python", "[paraview]") {
  if (std::system("python3 -c 'import ast' > /dev/null 2>&1") != 0) {
    WARN("no python3: not parsed");
    return;
  }
  const Case c = load_case_from_string(minimal, "cases/pv.toml");
  const fs::path dir = fresh_folder("gransph_paraview_python");
  write_paraview_script(c, dir);
  const std::string cmd = "python3 -c 'import ast, sys; ast.parse(open(sys.argv[1], encoding=\"utf-8\").read())' " +
                          (dir / "pv_case_paraview.py").string();
  CHECK(std::system(cmd.c_str()) == 0);
  fs::remove_all(dir);
}
