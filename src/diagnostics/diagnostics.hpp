#pragma once
// What users compare with experiments, measured relative to the bed (Bed::local): front position
// along the bed from the back wall (arc length), runout, heights normal to the bed, deposit
// profile; and the block averages of the simple-shear test.
#include <cmath>
#include <functional>
#include <optional>
#include <vector>

#include "bed/bed.hpp"
#include "material/material.hpp"
#include "particles/particles.hpp"
#include "sph/kernel.hpp"

namespace gransph {

struct FrameDiagnostics {
  double time = 0, front_position = 0, runout = 0, max_speed = 0, kinetic_energy = 0, max_height = 0;
  // For the at-rest test: the largest speed among the particles of the bulk (as front_position
  // counts them), so that a few particles thrown ahead, still rolling, do not keep a run going,
  // while any part of the bulk still moving does (an rms speed let a thin front creep at 5 times
  // the rest speed).
  double bulk_max_speed = 0;
  // Among the flowing material particles, the fraction that the tension cut-off has left without
  // stress (StressFreeTest); NaN when no particle flows (at t = 0, at rest).
  double stress_free_fraction = NAN;
  // The front's travel in the world since t = 0, its points on the bed: horizontal, and the travel
  // angle atan(drop / horizontal travel) [deg] (the Fahrböschung of landslide practice; NaN
  // before it has moved). Radial fronts travel on a level bed: the runout, and 0.
  double horizontal_travel = 0, travel_angle = NAN;
};

// Which particles count as flowing, and which of them carry no stress: the material answers
// (Material::is_stress_free). With the rate pressure the tension cut-off (material/drucker_prager.cpp)
// moves a particle to the apex of the cone, I₁ = κ/α_φ (0 without cohesion), and the return to the
// cone then removes its shear too. Such particles lie at the apex to round-off (|ΔI₁| < 1e-12 Pa in
// the default case), every loaded one at least 0.1 Pa below it; the tolerance, 1e-9 K (an elastic
// volumetric strain of 3·10⁻¹⁰), lies in that gap for any stiffness. With the state pressure a
// particle below ρ_c is disconnected (σ = 0).
struct StressFreeTest {
  std::optional<Material> material;  // none: no particle counts as stress-free
  double flowing_speed = 0;          // [m/s]: flowing when |u| > this
};
StressFreeTest stress_free_test(const Material& m, double flowing_speed);
bool is_stress_free(const StressFreeTest& t, const Tensor3& sigma, double rho);

// Where the front is measured from: along the bed from the back wall (arc length s), or, for a
// cylindrical column in 3D, radially from its axis (s = x_axis, z = z_axis), over the whole bed.
struct FrontGeometry {
  bool radial = false;
  double x_axis = 0, z_axis = 0;
};

// The front: the farthest material particle of the bulk — the largest group of particles along
// the bed with no gap wider than `gap` between neighbours (particles beyond such a gap have left
// the bulk). Returned as the particle's outer edge, x + Δx/2. In 3D the farthest over the width;
// radial (a cylinder): the bulk's largest distance from the axis, + Δx/2 (runout = R∞ − R₀).
template <int Dim>
double front_position(const Particles<Dim>& p, const Bed& bed, double dx, double gap, const FrontGeometry& g = {});

// `initial_front` is the front at t = 0; kinetic energy per unit thickness in 2D (J/m), in J in 3D.
template <int Dim>
FrameDiagnostics measure(const Particles<Dim>& p, const Bed& bed, double time, double dx, double gap, double initial_front,
                         const StressFreeTest& stress_free, const FrontGeometry& g = {});

// measure() in three parts, so that particles spread over MPI ranks are measured as one set (the
// run combines the parts over the ranks; a serial run has one part):
// 1. bulk_runs: a set's particles sorted along the bed, split into runs wherever two neighbours are
//    more than `gap` apart; bulk_of: the bulk of all sets' runs together (runs within `gap` of each
//    other merged), the run with the most particles (ties: the one nearer the back wall);
struct BulkRun {
  double begin, end;
  long count;
};
struct BulkExtent {
  double begin, end;
};
template <int Dim>
std::vector<BulkRun> bulk_runs(const Particles<Dim>& p, const Bed& bed, double gap, const FrontGeometry& g = {});
BulkExtent bulk_of(std::vector<BulkRun> runs, double gap);
// 2. frame_partial: a set's sums and maxima given the bulk. The kinetic energy is summed exactly, in
//    fixed point (units of 2⁻⁹⁰ J), so that any split of the particles gives the same digits;
__extension__ typedef __int128 FixedPointSum;  // (GCC's 128-bit integer)
struct FramePartial {
  FixedPointSum kinetic_energy = 0;
  double max_speed2 = 0, bulk_max_speed2 = 0, max_height = 0;
  long flowing = 0, flowing_stress_free = 0;
};
template <int Dim>
FramePartial frame_partial(const Particles<Dim>& p, const Bed& bed, const BulkExtent& bulk, double dx,
                           const StressFreeTest& stress_free, const FrontGeometry& g = {});
// 3. frame_diagnostics: the frame's figures from all sets' partials added (maxima taken).
FrameDiagnostics frame_diagnostics(const FramePartial& all, const BulkExtent& bulk, const Bed& bed, double time,
                                   double dx, double initial_front, const FrontGeometry& g = {});

struct ProfilePoint {
  double x, height;  // arc length along the bed, height normal to it
};
// The free surface normal to the bed, every Δx/2 along it from the back wall (x = 0) to 2h past
// the bulk's front: the contour c = ½ of the colour function c(x, y) = Σ_b V_b W(|x − x_b|, h)
// (V_b = m_b/ρ_b; c ≈ 1 inside the material, 0 outside, ½ across its edge) of the particles
// between the back wall and the bulk's front (particles thrown ahead do not count). At each x the
// height is the largest y at which c ≥ ½, found on a grid Δx/8 apart normal to the bed and
// interpolated linearly between grid points; 0 where c < ½ at every height (no material). The
// bed and the back wall are walls, not free surfaces: the particles are mirrored across them,
// so the contour does not bend down along them (the top of a layer one particle thick stands at
// its thickness Δx). In 3D: in the material's mid-plane z = mean z. The highest particle per Δx bin, used before, zig-zagged by Δx at thin
// fronts, where columns hold one particle or none.
// (Computed in the bed's coordinates (s, n): on a straight bed its own frame.)
//
// On several ranks each rank passes its own material and the reductions over the ranks; the
// profile is then the same on every rank, and the serial one to the bit: the colour function is
// summed in fixed point (integers of 2⁻⁵⁶; deposit_profile.cpp), the mean z too, so neither the
// split of the particles nor the order of the terms changes it. What a rank holds: its own
// sources, each column's highest source (8 bytes a column, reduced), and the sums of a block of
// grid points per column still open (at most 2²² integers a round: 32 MiB), reduced.
struct ProfileReduce {
  // element-wise over the ranks, in place (serial: nothing to do)
  std::function<void(double*, int)> max = [](double*, int) {};
  std::function<void(long*, int)> sum = [](long*, int) {};
  // the bulk (bulk_of) of every rank's runs
  std::function<BulkExtent(std::vector<BulkRun>, double)> bulk = [](std::vector<BulkRun> runs, double gap) {
    return bulk_of(std::move(runs), gap);
  };
};
template <int Dim>
std::vector<ProfilePoint> deposit_profile(const Particles<Dim>& p, const Bed& bed, const Kernel& W, double dx,
                                          double gap, const ProfileReduce& reduce = {});

struct ShearDiagnostics {
  double shear_strain, shear_stress, sigma_xx, sigma_yy, sigma_zz, I1, sqrt_J2, plastic_strain;
};
// Averages over the material block.
template <int Dim>
ShearDiagnostics measure_shear(const Particles<Dim>& p, double shear_strain);

}  // namespace gransph
