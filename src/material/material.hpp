#pragma once
// The material seam: everything the solver, the wall contact, the diffusive term and the
// diagnostics ask of a constitutive model, and nothing else. A model is a value type with
//   static Material from_case(const Case&)
//   StressUpdate update(σ, ε̇, ω, Δt, substeps, extra_rate) const   the stress step of one particle
//   double yield_stress(σ) const                        the strength the diffusive term's η uses (I&G 15)
//   void limit_wall_contact(Tensor3& σ) const           what a wall may carry (no pull, the cone)
//   double p_wave_speed(ρ) const, bulk_modulus(), shear_modulus()
//   bool is_stress_free(σ, tolerance) const             emptied by the tension cut-off
// Drucker–Prager (drucker_prager.hpp) is the one model for now; a second one implements the same
// members and `Material` becomes the Solver's template parameter.
#include "case/case.hpp"
#include "material/drucker_prager.hpp"

namespace gransph {

using Material = DruckerPrager;

inline Material material_from_case(const Case& c) {
  return DruckerPrager::from_parameters(c.youngs_modulus, c.poisson_ratio, c.friction_angle, c.dilatancy_angle,
                                        c.cohesion);
}

}  // namespace gransph
