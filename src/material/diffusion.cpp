#include "material/diffusion.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace gransph {

Diffusion parse_diffusion(const std::string& name) {
  if (name == "dp") return Diffusion::dp;
  if (name == "mc") return Diffusion::mc;
  if (name == "eta0") return Diffusion::eta0;
  if (name == "none") return Diffusion::none;
  if (name == "artificial_viscosity") return Diffusion::artificial_viscosity;
  throw Error("unknown diffusion model '" + name + "'");
}

std::string to_string(Diffusion d) {
  switch (d) {
    case Diffusion::dp: return "dp";
    case Diffusion::mc: return "mc";
    case Diffusion::eta0: return "eta0";
    case Diffusion::none: return "none";
    case Diffusion::artificial_viscosity: return "artificial_viscosity";
  }
  return "?";
}

template <int Dim>
double diffusion_coefficient(const DiffusionParameters& p, const DruckerPrager& m, const Tensor3& sigma,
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
    yield_stress = m.yield_stress(sigma);  // (I&G 15), with cohesion
  } else {
    // Savage's Mohr–Coulomb form (I&G 16) with the mean stress: in 2D the in-plane one
    const double p_mean = p.dimension == 3 ? -sigma.trace() / 3.0 : -0.5 * (sigma(0, 0) + sigma(1, 1));
    yield_stress = std::max(p_mean, 0.0) * m.sin_phi;
  }
  if (!(rate > 0.0)) return p.eta_max;
  return std::clamp(yield_stress / (2.0 * rate), p.eta_min, p.eta_max);
}

template double diffusion_coefficient<2>(const DiffusionParameters&, const DruckerPrager&, const Tensor3&,
                                         const Mat<2>&, double);
template double diffusion_coefficient<3>(const DiffusionParameters&, const DruckerPrager&, const Tensor3&,
                                         const Mat<3>&, double);

}  // namespace gransph
