#pragma once
// The SPH time step (METHOD.md §2–4): neighbours → velocity gradient, density rate → stress
// rate, plasticity, corrections → η → accelerations → kick-drift-kick leapfrog.
// Works in the bed-aligned frame: gravity g(sin θ, −cos θ).
#include <array>
#include <string>

#include "case/case.hpp"
#include "case/geometry.hpp"
#include "material/diffusion.hpp"
#include "material/drucker_prager.hpp"
#include "particles/particles.hpp"
#include "sph/kernel.hpp"
#include "sph/neighbours.hpp"

namespace gransph {

enum class BedCondition { no_slip, free_slip, friction };
enum class Setup { collapse, simple_shear };

// Wall-clock seconds spent per phase, summed over steps.
struct PhaseTimes {
  double neighbours = 0, boundary = 0, stress = 0, forces = 0, integration = 0;
  double total() const { return neighbours + boundary + stress + forces + integration; }
};

class Solver {
 public:
  explicit Solver(const Case& c);

  // Advance by dt (≤ stable_dt()).
  void step(double dt);
  // Largest stable step for the current state (METHOD.md §4).
  double stable_dt() const;

  const Particles& particles() const { return p_; }
  Particles& particles() { return p_; }
  const Case& case_() const { return case_data_; }
  const DruckerPrager& material() const { return material_; }
  const Kernel& kernel() const { return kernel_; }
  const Domain& domain() const { return domain_; }
  double time() const { return time_; }
  long steps() const { return steps_; }
  double p_wave_speed() const { return c_p_; }
  Vec gravity() const { return gravity_; }
  const PhaseTimes& timers() const { return timers_; }
  std::size_t neighbour_pairs() const { return nbr_.pairs(); }

 private:
  void build_neighbours();
  void prescribe_shear_velocity();
  void boundary_velocity();
  void stress_update(double dt);
  void boundary_stress();
  void accelerations();
  void check_domain() const;

  Case case_data_;
  DruckerPrager material_;
  DiffusionParameters diffusion_;
  Kernel kernel_;
  Domain domain_;
  Particles p_;
  NeighbourList nbr_;
  Setup setup_;
  BedCondition condition_;
  Vec gravity_;
  double c_p_, h_, dx_, rho0_, tan_bed_friction_;
  bool corrected_gradient_, summation_density_;
  double time_ = 0.0, last_dt_ = 0.0;
  long steps_ = 0;
  std::vector<double> drho_dt_;
  std::vector<Mat> s_rho2_;  // in-plane σ/ρ² per particle, scratch of accelerations()
  PhaseTimes timers_;
};

}  // namespace gransph
