// 2D results are a fixed point of refactoring: each shipped 2D case (and the options the step
// branches on) advanced a few hundred steps gives exactly the state the solver gave before the
// architecture of issue 11 (dimension as a template, phases, field registry, material seam, bed).
// The reference hashes were printed by the solver at commit 717f8fc, then again after issue 14's
// second part regrouped floating-point operations (round-off only: see its commit); where the
// physics or the round-off changes on purpose, regenerate them (GRANSPH_PRINT_STATE_HASH=1 prints the
// new values) and say so in the commit. Frames are a function of this state, so equal hashes mean bit-identical frames.
// Issue 14's stress sub-steps and C_cfl = 0.6 changed the defaults on purpose: the old hashes are kept
// for the old scheme (numerics.cfl = 0.2, max_substeps = 1, which reproduce it exactly), and a second
// set, printed by the solver of that change, holds the defaults.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numeric>
#include <string>
#include <vector>

#include "case/case.hpp"
#include "solver/solver.hpp"

using namespace gransph;

namespace {

struct Fnv {
  std::uint64_t h = 1469598103934665603ull;
  void add(const void* data, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  }
  void add(double v) { add(&v, sizeof v); }
};

// Every field the frames, diagnostics and checkpoints are made of, in id order.
std::uint64_t state_hash(const Solver<2>& s) {
  const auto& p = s.particles();
  std::vector<std::size_t> by_id(p.size());
  std::iota(by_id.begin(), by_id.end(), std::size_t{0});
  std::sort(by_id.begin(), by_id.end(), [&](std::size_t a, std::size_t b) { return p.id[a] < p.id[b]; });
  Fnv f;
  f.add(s.time());
  for (std::size_t i : by_id) {
    for (int k = 0; k < p.x[i].size(); ++k) f.add(p.x[i][k]), f.add(p.u[i][k]);
    for (int k = 0; k < 9; ++k) f.add(p.sigma[i](k));
    f.add(p.rho[i]);
    if (p.is_material(i)) {
      for (int k = 0; k < p.a[i].size(); ++k) f.add(p.a[i][k]);
      f.add(p.plastic_strain[i]), f.add(p.eta[i]);
    }
  }
  return f.h;
}

struct Variant {
  const char* file;  // under cases/
  Overrides overrides;
  int steps;
  std::uint64_t hash;            // with `before` (below): the solver before the stress sub-steps
  std::uint64_t hash_substeps;   // at the defaults, with the stress sub-steps (issue 14)
};

// The stress integration and step of before issue 14's sub-steps (one explicit update per step at
// C_cfl = 0.2).
const Overrides before = {{"numerics.cfl", "0.2"}, {"numerics.max_substeps", "1"}};

// Each variant advanced its steps with `prefix` before its own overrides: its state hash.
void check_variants(const std::vector<Variant>& variants, const Overrides& prefix, bool substeps) {
  const bool print = std::getenv("GRANSPH_PRINT_STATE_HASH") != nullptr;
  for (auto v : variants) {
    v.overrides.insert(v.overrides.begin(), prefix.begin(), prefix.end());
    std::string label = v.file;
    for (const auto& [k, val] : v.overrides) label += " " + k + "=" + val;
    SECTION(label) {
      const Case c = load_case(std::string(GRANSPH_SOURCE_DIR) + "/cases/" + v.file, v.overrides);
      Solver<2> s(c);
      for (int i = 0; i < v.steps; ++i) s.step(s.stable_dt());
      const std::uint64_t h = state_hash(s);
      if (print) std::printf("%s: 0x%016llxull\n", label.c_str(), static_cast<unsigned long long>(h));
      CHECK(h == (substeps ? v.hash_substeps : v.hash));
    }
  }
}

// Coarse spacings keep each variant to a second or two; 600 steps pass six reorders.
std::vector<Variant> variants_2d() {
  return {
      {"inclined_collapse.toml", {}, 600, 0x955fef317d0ba71full, 0x30eaf7d5e1547592ull},
      {"inclined_collapse.toml", {{"numerics.particle_spacing", "0.01"}, {"bed.condition", "friction"},
                                  {"numerics.diffusion", "none"}}, 600, 0xe4a36e82e5ff597eull, 0xfab031b37389ff1bull},
      {"inclined_collapse.toml", {{"numerics.particle_spacing", "0.01"}, {"bed.condition", "free-slip"},
                                  {"numerics.diffusion", "artificial_viscosity"}, {"numerics.kernel", "wendland_c2"}},
       600, 0x90e17b6c684781e1ull, 0xb2158c9737596c59ull},
      {"inclined_collapse.toml", {{"numerics.particle_spacing", "0.01"}, {"numerics.density", "continuity"},
                                  {"numerics.velocity_gradient", "standard"}, {"numerics.diffusion", "mc"},
                                  {"numerics.stress_diffusion", "0.1"}, {"material.cohesion", "200"}},
       600, 0x10795c5efc8b14ffull, 0x85e7d70f117276b1ull},
      {"column_collapse_bui2008.toml", {{"numerics.particle_spacing", "0.005"}}, 600, 0xf5c0439d3c9ec426ull, 0x1c65476d0665a537ull},
      {"simple_shear.toml", {}, 600, 0x9b860a3c400321b6ull, 0x3ef468c68534fdacull},
      {"validation/block_slope_35_granular.toml", {{"numerics.particle_spacing", "0.004"}}, 600, 0xed208d8bc3dd2ecaull, 0xf26e5a5b329e9f1full},
  };
}

}  // namespace

TEST_CASE("2D runs are bit-identical to the solver before the refactor", "[regression]") {
  check_variants(variants_2d(), before, false);
}

TEST_CASE("2D runs at the defaults are bit-identical to the stress sub-steps of issue 14", "[regression]") {
  check_variants(variants_2d(), {}, true);
}
