#pragma once
// The diffusive term's coefficient η (I&G 12–17; METHOD.md §1): the paper's replacement for
// artificial viscosity, and the options to study it.
#include <string>

#include "core/types.hpp"
#include "material/drucker_prager.hpp"

namespace gransph {

enum class Diffusion { dp, mc, eta0, none, artificial_viscosity };

Diffusion parse_diffusion(const std::string& name);
std::string to_string(Diffusion d);

struct DiffusionParameters {
  Diffusion model = Diffusion::dp;
  double eta_min = 0.0, eta_max = 0.0;  // clip for dp and mc [Pa s]
  int dimension = 2;                    // mc: the in-plane mean stress in 2D, −I₁/3 in 3D
};

// η for one particle. eta0 = μ_e Δt (Hooke's own diffusion, I&G 13). ε̇ of the dimension (as the
// stress update takes it), or 3×3.
template <int Dim>
double diffusion_coefficient(const DiffusionParameters& p, const DruckerPrager& m, const Tensor3& sigma,
                             const Mat<Dim>& strain_rate, double eta0);
inline double diffusion_coefficient(const DiffusionParameters& p, const DruckerPrager& m, const Tensor3& sigma,
                                    const Tensor3& strain_rate, double eta0) {
  return diffusion_coefficient<3>(p, m, sigma, strain_rate, eta0);
}

}  // namespace gransph
