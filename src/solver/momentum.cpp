#include "solver/solver.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>

#include "reference/analytic.hpp"
#include "solver/pair_terms.hpp"
#include "solver/phase.hpp"

// The momentum phase: the acceleration of every material particle from its neighbours' stresses,
// the diffusive term, the bed's friction, the channel walls and gravity.
namespace gransph {

namespace {

constexpr double deg = reference::degree;

// The Coulomb bed's force on a particle from its bed contacts' sum `bed` (pushes along the summed
// normal `bed_normal`): the grip is at most tan δ times the push. Capped per particle, not per
// contact: the contacts' tangential parts from the pressure alone (the bed's lattice) cancel in the
// sum, and capping them one by one would bias the grip.
template <int Dim>
Vec<Dim> bed_grip(const Vec<Dim>& bed, const Vec<Dim>& bed_normal, double tan_friction) {
  const Vec<Dim> nrm = bed_normal.normalized();
  const double push = std::max(bed.dot(nrm), 0.0);
  const Vec<Dim> tangential = bed - bed.dot(nrm) * nrm;
  const double limit = tan_friction * push, t = tangential.norm();
  return push * nrm + (t > limit ? limit / t : 1.0) * tangential;
}

}  // namespace

template <int Dim>
void Solver<Dim>::accelerations() {
  // σ of the walls from boundary_stress, η from stress_update (and σ of the material, unchanged
  // since boundary_stress: one exchange instead of two).
  forward(halo_.stress, Ghosts::all);
  if (case_data_.av_reconstruction == "linear") forward(halo_.gradient, Ghosts::material);
  Stopwatch sw{timers_.forces};
  const std::size_t n = p_.n_material;
  const bool viscous = diffusion_.model != Diffusion::none && diffusion_.model != Diffusion::artificial_viscosity;
  const bool artificial = diffusion_.model == Diffusion::artificial_viscosity;
  const bool contact = case_data_.contact_threshold > 0.0;
  const double contact_threshold = case_data_.contact_threshold, K = material_.bulk_modulus();
  // In-plane σ/ρ² and V = m/ρ (of the updated ρ) of every particle a neighbour reads.
  s_rho2_.resize(p_.size());
  volume_.resize(p_.size());
  auto& s_rho2 = s_rho2_;
  auto& volume = volume_;
  for_listed([&](std::size_t i) {
    s_rho2[i] = in_space<Dim>(p_.sigma[i]) / (p_.rho[i] * p_.rho[i]);
    volume[i] = p_.mass[i] / p_.rho[i];
    // Contact pressure K (ρ/ρ₀ − 1 − threshold)₊: stress-free particles (tension cut) have
    // nothing else that keeps them apart, and would clump at free surfaces and cracks.
    if (i < n && contact) {
      const double excess = p_.rho[i] / rho0_ - 1.0 - contact_threshold;
      if (excess > 0.0) s_rho2[i].diagonal().array() -= K * excess / (p_.rho[i] * p_.rho[i]);
    }
  });

  with_options([&](auto viscous, auto artificial) {
    momentum<decltype(viscous)::value, decltype(artificial)::value>();
  }, viscous, artificial);
}

// The momentum sum of each material particle (I&G 2) with the diffusive term of its kind (template
// arguments: no test of it per pair; the pair formulas in pair_terms.hpp), the bed friction, the
// channel's side walls, and gravity.
template <int Dim>
template <bool Viscous, bool Artificial>
void Solver<Dim>::momentum() {
  const std::size_t n = p_.n_material;
  const pairs::Dissipation dissipation{0.01 * h_ * h_, h_, c_p_, case_data_.av_alpha, case_data_.av_beta,
                                       case_data_.av_pairs == "all", case_data_.av_reconstruction == "linear"};
  // The side walls of a quasi-2D channel (docs/method.md §6.4): Coulomb friction tan δ_w 2|σ_zz|/W per
  // unit volume against the velocity, at most what stops the particle within the step.
  const bool channel = Dim == 2 && case_data_.channel_width > 0.0 && last_stress_dt_ > 0.0;
  const double wall_grip = channel ? 2.0 * std::tan(case_data_.side_wall_friction_angle * deg) / case_data_.channel_width : 0.0;
  const double inv_dt = channel ? 1.0 / last_stress_dt_ : 0.0;
  const auto& s_rho2 = s_rho2_;
  const std::uint8_t* ghost = ghosts();
  const auto& volume = volume_;
#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < n; ++a) {
    if (ghost && ghost[a]) continue;
    V acc = V::Zero(), bed = V::Zero(), bed_normal = V::Zero();
    const V xa = p_.x[a], ua = p_.u[a];
    const M s_a = s_rho2[a];
    const double rho_a = p_.rho[a], eta_a = p_.eta[a], inv_rho_a = 1.0 / rho_a;
    // acc_q += the force per unit mass of pair(s) q (neighbours b) on a; a wall's dummies carry a's own η.
    auto add_force = [&](auto& acc_q, const auto& q, const auto& b, bool wall) {
      using L = std::decay_t<decltype(acc_q[0])>;
      const auto nb = pairs::neighbour<L>(p_, nbr_, volume, q, b, xa, ua);
      auto s_ab = [&](int i, int k) -> L { return s_a(i, k) + pairs::gather<L>(b, [&](auto j) { return s_rho2[j](i, k); }); };
      const L eta_ab = eta_a + (wall ? pairs::gather<L>(b, [&](auto) { return eta_a; })
                                     : pairs::gather<L>(b, [&](auto j) { return p_.eta[j]; }));
      const L rho_b = pairs::gather<L>(b, [&](auto j) { return p_.rho[j]; });
      L ux_resolved = L(0.0);  // (the reconstruction's pairs run one at a time: L is double there)
      if constexpr (Artificial && std::is_same_v<L, double>)
        if (dissipation.reconstruct) {
          const M& grad_a = p_.velocity_gradient[a];  // a wall's dummy carries a's own gradient
          ux_resolved = pairs::resolved_ux<Dim>(nb.x_ab, grad_a, wall ? grad_a : p_.velocity_gradient[b[0]]);
        }
      pairs::add_force<Dim, Viscous, Artificial>(acc_q, nb, s_ab, eta_ab, inv_rho_a, rho_a, rho_b, ux_resolved,
                                                 dissipation);
    };
    // One pair: its force alone (as a vector).
    auto force = [&](std::uint32_t q, bool wall) {
      std::array<double, Dim> f{};
      add_force(f, pairs::Index<double>{q}, pairs::Index<double>{nbr_.j(q)}, wall);
      return V(Eigen::Map<const V>(f.data()));
    };
    auto q = nbr_.begin(a);
    const auto wall = nbr_.wall_begin(a);
    if (!Artificial || !dissipation.reconstruct) {
      // Material neighbours two at a time (lanes), the lanes' partial sums added at the end.
      using L = Eigen::Array2d;
      std::array<L, Dim> acc2;
      acc2.fill(L::Zero());
      for (; q + 1 < wall; q += 2) add_force(acc2, pairs::Index<L>{q, q + 1}, pairs::Index<L>{nbr_.j(q), nbr_.j(q + 1)}, false);
      for (int i = 0; i < Dim; ++i) acc[i] = pairs::lane_sum(acc2[i]);
    }
    for (; q < wall; ++q) acc += force(q, false);  // the last of an odd count (or all, with the reconstruction)
    for (auto q = wall; q < nbr_.end(a); ++q) {
      const auto b = nbr_.j(q);
      V f = force(q, true);
      if (condition_of(b) == BedCondition::friction) {
        // Coulomb bed: a bed contact can push but not pull (no adhesion); the particle's bed
        // forces are summed, then capped together below.
        const V& nb = p_.wall_normal(b);
        const double f_n = f.dot(nb);
        if (f_n < 0.0) f -= f_n * nb;
        bed += f;
        bed_normal += std::max(f_n, 0.0) * nb;
      } else {
        acc += f;
      }
    }
    if (bed_normal.squaredNorm() > 0.0) acc += bed_grip(bed, bed_normal, tan_bed_friction_);  // (no push, no grip)
    if (channel) {
      const double speed = ua.norm();
      if (speed > 0.0) acc -= std::min(wall_grip * std::abs(p_.sigma[a](2, 2)) * inv_rho_a, speed * inv_dt) / speed * ua;
    }
    p_.a[a] = acc + gravity_;
  }
}

template void Solver<2>::accelerations();
template void Solver<3>::accelerations();

}  // namespace gransph
