#pragma once
// The stress split into a pressure from the density state and a rate-form deviator (docs/method.md
// §6.1), shared by the models that use it: p = K max(0, ρ/ρ_c − 1) from a density that is carried
// (continuity), never reset, so that nothing stored moves when a particle disconnects; the
// deviator by Hooke's law with the Jaumann rate, returned by the model.
#include <algorithm>
#include <cmath>

#include "core/types.hpp"

namespace gransph {

struct StatePressure {
  double K = 0.0, rho_c = 0.0;  // bulk modulus, critical density
  // Connected (a solid) at and above ρ_c; below it a grain gas that carries no stress.
  bool connected(double rho) const { return rho >= rho_c; }
  double pressure(double rho) const { return K * std::max(0.0, rho / rho_c - 1.0); }  // (M6.1)
  // The density that carries p: ρ_c (1 + p/K) (the initial state, consistent with σ⁰).
  double density_of(double p) const { return rho_c * (1.0 + std::max(p, 0.0) / K); }
};

// The deviator of σ after Δt of Hooke's law with the Jaumann rate (I&G 3 without its plastic
// terms): s + Δt (ωs − sω + 2G ė + dev r), ė the deviatoric strain rate (its zz part −tr ε̇/3 in
// plane strain), r an extra stress rate (the stress diffusion). ωσ − σω = ωs − sω: the isotropic
// part commutes.
template <int Dim>
inline Tensor3 trial_deviator(const Tensor3& sigma, const Mat<Dim>& strain_rate, const Mat<Dim>& spin, double G,
                              double dt, const Tensor3& extra_rate) {
  Tensor3 s = sigma;
  s.diagonal().array() -= sigma.trace() / 3.0;
  const Mat<Dim> s_d = s.template topLeftCorner<Dim, Dim>();
  Tensor3 rate = embed<Dim>(Mat<Dim>(spin * s_d - s_d * spin));
  rate.template topLeftCorner<Dim, Dim>() += 2.0 * G * strain_rate;
  rate += extra_rate;
  rate.diagonal().array() -= (2.0 * G * strain_rate.trace() + extra_rate.trace()) / 3.0;
  return s + dt * rate;
}

// √J₂ = |s|/√2 of a deviator: the equivalent shear stress τ.
inline double equivalent_shear_stress(const Tensor3& s) { return std::sqrt(0.5 * s.squaredNorm()); }

}  // namespace gransph
