// 2D results are a fixed point of refactoring: each shipped 2D case (and the options the step
// branches on) advanced a few hundred steps gives exactly the state the solver gave before the
// architecture of issue 11 (dimension as a template, phases, field registry, material seam, bed).
// The reference hashes were printed by the solver at commit 717f8fc, then again after issue 14's
// second part regrouped floating-point operations (round-off only: see its commit); where the
// physics or the round-off changes on purpose, regenerate them (GRANSPH_PRINT_STATE_HASH=1 prints the
// new values) and say so in the commit. Frames are a function of this state, so equal hashes mean bit-identical frames.
// Issue 14's stress sub-steps and C_cfl = 0.6 changed the defaults on purpose: the first hash of each
// variant holds the old scheme (numerics.cfl = 0.2, max_substeps = 1), the second the defaults. Both
// were printed again when the 2D update moved to the four plane-strain components (round-off only:
// tests/unit/test_drucker_prager.cpp holds it to the 3D update of the same state; the 5 mm Bui
// column's frames at C_cfl = 0.2 stay identical in every bit over their first 0.01 s), and once more
// when that update came to carry √J₂ from one sub-step to the next and to multiply by 1/√3 and
// 1/(√3 G) in place of dividing (round-off only; the same unit test holds it). Issue 26 wrote each
// pair formula once for the scalar and the two-lane loops (solver/pair_terms.hpp): the scalar loop's
// Eigen m_b ((σ_a/ρ_a² + σ_b/ρ_b²) ∇W) folded m_b into the matrix before the product, a rounding the
// lanes never had; both now round as the lanes did (round-off only; simple shear, which has no
// momentum sum, keeps its hashes). The artificial viscosity's momentum sum then moved to the two
// lanes too (each pair's force has the scalar loop's bits, test_pair_terms; the lanes' partial sums
// are added at the row's end, another order of the same terms): the artificial-viscosity variant's
// two hashes were printed again (round-off only).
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
  std::uint64_t hash;            // with `before` (below): the old scheme, one update per step at C_cfl 0.2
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
      {"inclined_collapse.toml", {}, 600, 0x36af00fd465a28f9ull, 0xbbbf4f85eec19f0eull},
      {"inclined_collapse.toml", {{"numerics.particle_spacing", "0.01"}, {"bed.condition", "friction"},
                                  {"numerics.diffusion", "none"}}, 600, 0xd29300dfe88942d2ull, 0x4fb8b94097e9dbc2ull},
      {"inclined_collapse.toml", {{"numerics.particle_spacing", "0.01"}, {"bed.condition", "free-slip"},
                                  {"numerics.diffusion", "artificial_viscosity"}, {"numerics.kernel", "wendland_c2"}},
       600, 0xb96014add6d9c69cull, 0xf37b739c5ea212a9ull},
      {"inclined_collapse.toml", {{"numerics.particle_spacing", "0.01"}, {"numerics.density", "continuity"},
                                  {"numerics.velocity_gradient", "standard"}, {"numerics.diffusion", "mc"},
                                  {"numerics.stress_diffusion", "0.1"}, {"material.cohesion", "200"}},
       600, 0xd1ac7ea8b5a3fe77ull, 0x5e08f2f4021e7564ull},
      {"column_collapse_bui2008.toml", {{"numerics.particle_spacing", "0.005"}}, 600, 0xe87efaa4815f822eull, 0xf567c0c49cd2005dull},
      {"simple_shear.toml", {}, 600, 0xdb8674d3bb6c9140ull, 0x9a0b7a4e900d758eull},
      {"validation/block_slope_35_granular.toml", {{"numerics.particle_spacing", "0.004"}}, 600, 0xa18a4e2c3ee88dbcull, 0x4b37fdfde40ef0a5ull},
  };
}

}  // namespace

TEST_CASE("2D runs are bit-identical to the solver before the refactor", "[regression]") {
  check_variants(variants_2d(), before, false);
}

TEST_CASE("2D runs at the defaults are bit-identical to the stress sub-steps of issue 14", "[regression]") {
  check_variants(variants_2d(), {}, true);
}
