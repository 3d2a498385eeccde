#pragma once
// Structure-of-arrays particle storage. Material particles occupy [0, n_material), boundary
// (dummy) particles [n_material, size()). Positions and vectors are in the bed-aligned frame.
#include <cstdint>
#include <vector>

#include "core/types.hpp"

namespace gransph {

struct Particles {
  std::size_t n_material = 0;

  // every particle
  std::vector<Vec> x, u;          // position, velocity
  std::vector<double> mass, rho;  // mass, density
  std::vector<Tensor3> sigma;     // Cauchy stress, tension positive
  std::vector<std::int64_t> id;   // stable identity over reordering
  std::vector<Vec> normal;        // boundary: wall normal into the material; material: unused

  // material state
  std::vector<Vec> x0, a;                // initial position (for displacement), acceleration
  std::vector<double> plastic_strain;    // accumulated equivalent plastic strain ε̄_p
  std::vector<double> eta;               // diffusion coefficient used in the last step [Pa s]
  std::vector<double> strain_rate_norm;  // |ε̇| of the last step [1/s]

  std::size_t size() const { return x.size(); }
  std::size_t n_boundary() const { return size() - n_material; }
  bool is_material(std::size_t i) const { return i < n_material; }

  void add(const Vec& pos, double m, double density, const Tensor3& stress, Kind kind,
           const Vec& wall_normal = Vec::Zero());

  // Permute: new position k holds old particle order[k]. The permutation must map the material
  // range onto itself (and so the boundary range onto itself). For cache locality. `scratch` is
  // kept by the caller, so there is no allocation once it is large enough.
  void reorder(const std::vector<std::uint32_t>& order, std::vector<double>& scratch);
};

}  // namespace gransph
