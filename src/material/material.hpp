#pragma once
// The material seam (docs/method.md §1, §6): everything the solver, the wall contact, the diffusive
// term, the diagnostics and the output ask of a constitutive model. A model is a value type with
//   static constexpr const char* name                  its material.model value
//   static constexpr default_pressure, default_diffusion, default_av_pairs, default_av_alpha: a case's
//                                                      defaults of those keys for it
//   static Model from_case(const Case&)                its keys read and checked (errors name them)
//   StressUpdate update<Dim>(σ, ρ, ε̇, ω, Δt, substeps, extra_rate) const   one particle's stress step
//   double yield_stress(σ) const                       the strength the diffusive term's η uses (I&G 15)
//   void limit_wall_contact(Tensor3& σ) const          what a wall may carry (no pull, the yield surface)
//   double p_wave_speed(ρ) const, bulk_modulus(), shear_modulus()
//   bool is_stress_free(σ, ρ) const                    carries no stress (cut off, or disconnected)
//   double initial_density(σ⁰, ρ₀) const               the density that carries σ⁰
//   double flowing_friction() const                    τ/p of slow steady simple shear
// Registering a model is one line: its type in `Models`. The hot loops take the model as a template
// parameter through visit(), chosen once per phase: no call through a pointer per particle.
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "core/types.hpp"
#include "material/drucker_prager.hpp"
#include "material/mu_i.hpp"

namespace gransph {

struct Case;

using Models = std::variant<DruckerPrager, MuI>;

class Material {
 public:
  // The model the case names (material.model), built from its keys.
  static Material from_case(const Case& c);
  // The names material.model allows, in registration order (the first is the default).
  static std::vector<std::string> names();
  // The model's defaults of material.pressure and numerics.diffusion (the name must be registered).
  struct Defaults {
    std::string pressure, diffusion, av_pairs;
    double av_alpha;
  };
  static Defaults defaults_of(const std::string& model);
  // A model built by hand (tests).
  explicit Material(Models m) : model_(std::move(m)) {}

  // f(model) with the concrete model: for loops over particles.
  template <class F>
  decltype(auto) visit(F&& f) const {
    return std::visit(std::forward<F>(f), model_);
  }

  std::string name() const;
  double p_wave_speed(double rho) const;
  double bulk_modulus() const;
  double shear_modulus() const;
  double yield_stress(const Tensor3& sigma) const;
  bool is_stress_free(const Tensor3& sigma, double rho) const;
  double initial_density(const Tensor3& sigma0, double rho0) const;
  double flowing_friction() const;
  // The steepest bed a cohesionless layer rests on: atan(flowing_friction()) [deg].
  double arrest_angle() const;

 private:
  Models model_;
};

}  // namespace gransph
