#pragma once
// The diffusive term's coefficient η (I&G 12–17; docs/method.md §1): the paper's replacement for
// artificial viscosity, and the options to study it. Of any material model: η asks the model's
// yield stress (material/material.hpp).
#include <algorithm>
#include <cmath>
#include <string>

#include "core/types.hpp"

namespace gransph {

enum class Diffusion { dp, mc, eta0, none, artificial_viscosity };

Diffusion parse_diffusion(const std::string& name);
std::string to_string(Diffusion d);

struct DiffusionParameters {
  Diffusion model = Diffusion::dp;
  double eta_min = 0.0, eta_max = 0.0;  // clip for dp and mc [Pa s]
  int dimension = 2;                    // mc: the in-plane mean stress in 2D, −I₁/3 in 3D
  double sin_phi = 0.0;                 // mc: sin φ of material.friction_angle
};

// |ε̇| = √(½ ε̇:ε̇)
template <int Dim>
inline double strain_rate_norm(const Mat<Dim>& strain_rate) {
  return std::sqrt(0.5 * strain_rate.squaredNorm());
}

// η for one particle of `model` (any model of the seam: its yield_stress(σ)). eta0 = μ_e Δt
// (Hooke's own diffusion, I&G 13). ε̇ of the dimension (as the stress update takes it), or 3×3.
template <int Dim, class Model>
double diffusion_coefficient(const DiffusionParameters& p, const Model& model, const Tensor3& sigma,
                             const Mat<Dim>& strain_rate, double eta0) {
  switch (p.model) {
    case Diffusion::none:
    case Diffusion::artificial_viscosity: return 0.0;
    case Diffusion::eta0: return eta0;
    case Diffusion::dp:
    case Diffusion::mc: break;
  }
  const double rate = strain_rate_norm<Dim>(strain_rate);  // |ε̇| = √(½ ε̇:ε̇)
  double yield_stress;
  if (p.model == Diffusion::dp) {
    yield_stress = model.yield_stress(sigma);  // (I&G 15), with cohesion
  } else {
    // Savage's Mohr–Coulomb form (I&G 16) with the mean stress: in 2D the in-plane one
    const double p_mean = p.dimension == 3 ? -sigma.trace() / 3.0 : -0.5 * (sigma(0, 0) + sigma(1, 1));
    yield_stress = std::max(p_mean, 0.0) * p.sin_phi;
  }
  if (!(rate > 0.0)) return p.eta_max;
  return std::clamp(yield_stress / (2.0 * rate), p.eta_min, p.eta_max);
}
template <class Model>
double diffusion_coefficient(const DiffusionParameters& p, const Model& model, const Tensor3& sigma,
                             const Tensor3& strain_rate, double eta0) {
  return diffusion_coefficient<3>(p, model, sigma, strain_rate, eta0);
}

}  // namespace gransph
