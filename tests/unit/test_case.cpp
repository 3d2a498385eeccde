// Case files: defaults, overrides, and bad input that names the file, the key and what is allowed.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "case/case.hpp"
#include "core/error.hpp"

using namespace gransph;

namespace {
const std::string minimal = R"(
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
particle_spacing = 0.005
)";

std::string error_of(const std::string& text, const Overrides& o = {}) {
  try {
    load_case_from_string(text, "cases/bad.toml", o);
  } catch (const CaseError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("a minimal case resolves every key with its default", "[case]") {
  const Case c = load_case_from_string(minimal, "cases/minimal.toml");
  CHECK(c.name == "minimal");
  CHECK(c.setup == "collapse");
  CHECK(c.smoothing_ratio == 1.2);
  CHECK(c.kernel == "cubic_spline");
  CHECK(c.diffusion == "dp");
  CHECK(c.condition == "no-slip");
  CHECK(c.k0 == Approx(1.0 - std::sin(19.8 * M_PI / 180.0)));
  CHECK(c.bed_friction_angle == 19.8);
  // η_max = α_φ ρ g H / (4 √(g/H)), independent of the spacing
  CHECK(c.eta_max == Approx(0.11081 * 2650 * 9.81 * 0.1 / (4 * std::sqrt(9.81 / 0.1))).epsilon(1e-4));
  const Case fine = load_case_from_string(minimal, "cases/minimal.toml", {{"numerics.particle_spacing", "0.0025"}});
  CHECK(fine.eta_max == c.eta_max);
  CHECK(c.eta_min == Approx(1e-3 * c.eta_max));
  for (const auto& k : schema_documentation()) {
    INFO(k.section << "." << k.key);
    CHECK(c.resolved[k.section][k.key].node() != nullptr);
  }
  // The resolved case printed by `gransph check` is itself a valid case that resolves the same.
  const Case again = load_case_from_string(to_toml(c), "cases/minimal.toml");
  CHECK(to_toml(again) == to_toml(c));
}

TEST_CASE("overrides from --set reach any key, typed as TOML, bare words as strings", "[case]") {
  const Case c = load_case_from_string(minimal, "cases/minimal.toml",
                                       {parse_override("numerics.kernel=wendland_c2"),
                                        parse_override("bed.inclination=15"), parse_override("case.name=\"run-2\""),
                                        parse_override("case.stop_at_rest=false")});
  CHECK(c.kernel == "wendland_c2");
  CHECK(c.inclination == 15.0);
  CHECK(c.name == "run-2");
  CHECK_FALSE(c.stop_at_rest);
  CHECK_THROWS_WITH(parse_override("numerics.kernel"), Catch::Contains("section.key=value"));
  CHECK_THROWS_WITH(parse_override("kernel=x"), Catch::Contains("section.key=value"));
}

TEST_CASE("bad case files name the file, the key and what is allowed", "[case]") {
  using Catch::Contains;
  auto with = [](const std::string& extra_section, const std::string& line) {
    std::string t = minimal;
    const auto at = t.find("[" + extra_section + "]");
    if (at == std::string::npos) return t + "\n[" + extra_section + "]\n" + line + "\n";
    return t.insert(t.find('\n', at) + 1, line + "\n");
  };
  // unknown key, with a suggestion
  std::string e = error_of(with("numerics", "eta_mx = 3.0"));
  CHECK_THAT(e, Contains("cases/bad.toml") && Contains("[numerics] eta_mx") && Contains("unknown key") &&
                    Contains("did you mean 'eta_max'"));
  // unknown section
  CHECK_THAT(error_of(with("materials", "x = 1")), Contains("[materials]") && Contains("unknown section"));
  // A dotted key thousands of levels deep would overflow toml++'s recursion: refused before parsing
  // (the fuzzer's 47 kB "k.k.k…= 1"), while dots in strings, comments and numbers do not count.
  std::string deep;
  for (int i = 0; i < 20000; ++i) deep += "k.";
  CHECK_THAT(error_of(deep + "k = 1\n"), Contains("line 1: a key nested more than 64 levels deep"));
  std::string dots(200, '.');
  CHECK_THAT(error_of(with("case", "name = \"" + dots + "\" # " + dots)), !Contains("nested"));
  // wrong type
  CHECK_THAT(error_of(with("case", "end_time = \"long\"")),
             Contains("[case] end_time") && Contains("expected number") && Contains("got a string"));
  // out of range
  CHECK_THAT(error_of(with("bed", "inclination = 95")),
             Contains("[bed] inclination") && Contains("out of range") && Contains("<= 80"));
  CHECK_THAT(error_of(with("case", "end_time = -1")), Contains("[case] end_time") && Contains("0 < value"));
  // not one of the choices
  CHECK_THAT(error_of(with("numerics", "diffusion = \"viscous\"")),
             Contains("[numerics] diffusion") && Contains("\"dp\", \"mc\", \"eta0\", \"none\", \"artificial_viscosity\""));
  // missing required
  std::string no_density = minimal;
  no_density.erase(no_density.find("density = 2650.0"), 17);
  CHECK_THAT(error_of(no_density), Contains("[material] density") && Contains("missing"));
  // inconsistent
  CHECK_THAT(error_of(with("case", "output_interval = 5.0")), Contains("[case] output_interval"));
  CHECK_THAT(error_of(with("material", "dilatancy_angle = 30")), Contains("[material] dilatancy_angle"));
  CHECK_THAT(error_of(with("numerics", "stress_diffusion = 2.0")),
             Contains("[numerics] stress_diffusion") && Contains("stress_diffusion × cfl <= 0.1"));
  CHECK_NOTHROW(load_case_from_string(with("numerics", "stress_diffusion = 0.15"), "cases/ok.toml"));
  // a periodic bed: nothing across it, the column filling the period, a period of at least 3 supports
  const std::string periodic = with("bed", "periodic = true\nback_wall = false");
  CHECK_THAT(error_of(with("bed", "periodic = true")), Contains("[bed] back_wall") && Contains("allowed: false"));
  CHECK_THAT(error_of(periodic), Contains("[column] width") && Contains("column.width = bed.length"));
  CHECK_NOTHROW(load_case_from_string(periodic, "cases/ok.toml", {{"column.width", "0.5"}}));
  CHECK_THAT(error_of(periodic, {{"column.width", "0.02"}, {"bed.length", "0.02"}}),
             Contains("[bed] length") && Contains("three kernel supports"));
  CHECK_THAT(error_of(minimal, {parse_override("numerics.particle_spacing=0.003")}),
             Contains("--set numerics.particle_spacing=0.003") && Contains("whole particles"));
  CHECK_THAT(error_of(minimal, {parse_override("column.k0=0.05")}), Contains("[column] k0") && Contains("yield surface"));
  // not TOML
  CHECK_THAT(error_of("[case\nname = 1"), Contains("cases/bad.toml") && Contains("line 1") && Contains("not valid TOML"));
  // NaN and inf are numbers TOML allows but no key does
  CHECK_THAT(error_of(with("case", "end_time = nan")), Contains("[case] end_time") && Contains("out of range"));
  // a missing file
  CHECK_THROWS_WITH(load_case("/nonexistent/case.toml"), Contains("/nonexistent/case.toml") && Contains("no such file"));
}

TEST_CASE("cases/README.md documents every key", "[case]") {
  std::ifstream in(std::string(GRANSPH_SOURCE_DIR) + "/cases/README.md");
  REQUIRE(in);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  for (const auto& k : schema_documentation()) {
    INFO("[" << k.section << "] " << k.key);
    CHECK(doc.find("| `" + k.key + "` |") != std::string::npos);
  }
}

TEST_CASE("the shipped cases load", "[case]") {
  for (const char* name : {"inclined_collapse", "column_collapse_bui2008", "simple_shear", "flume_slope_runout",
                           "terrain/hillslope_landslide"}) {
    INFO(name);
    const Case c = load_case(std::string(GRANSPH_SOURCE_DIR) + "/cases/" + name + ".toml");
    CHECK(c.name == std::filesystem::path(name).filename().string());
  }
  // The real-DEM case reads the GeoTIFF scripts/jacksboro_dem.py makes at set-up.
  const std::string dem_case = std::string(GRANSPH_SOURCE_DIR) + "/cases/terrain/jacksboro_landslide.toml";
  if (std::filesystem::exists(std::string(GRANSPH_SOURCE_DIR) + "/cases/terrain/jacksboro_dem.tif")) {
    const Case c = load_case(dem_case);
    CHECK(c.surface != nullptr);
    CHECK(c.release_volume > 1e4);
    CHECK(c.release_volume < 1e5);
  } else {
    WARN("cases/terrain/jacksboro_dem.tif is missing (scripts/jacksboro_dem.py makes it): its case not loaded");
  }
}

TEST_CASE("messages echo hostile keys and values printable and short", "[case]") {
  std::string long_key(5000, 'k');
  const std::string e = error_of(minimal + "\n[case]\n" + long_key + " = 1\n");
  CHECK_THAT(e, Catch::Contains("[case] kkkk") && Catch::Contains("…: unknown key"));
  CHECK(e.size() < 600);
  const std::string ctl = error_of(minimal + "\n[case]\nname = \"a\\u0001b\"\n");
  CHECK_THAT(ctl, Catch::Contains("\"a\\x01b\" has a character other than"));
  CHECK_THAT(error_of(minimal + "\n[case]\nname = \"" + std::string(300, 'n') + "\"\n"),
             Catch::Contains("[case] name: is 300 characters long; allowed: at most 100"));
}
