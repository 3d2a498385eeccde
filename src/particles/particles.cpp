#include "particles/particles.hpp"

#include <algorithm>
#include <cassert>
#include <type_traits>

#include "core/error.hpp"

namespace gransph {

void Particles::add(const Vec& pos, double m, double density, const Tensor3& stress, Kind kind,
                    const Vec& wall_normal) {
  // Material first: a material particle may only be added before any boundary particle.
  if (kind == Kind::material && n_material != size())
    throw Error("internal: material particles must be added before boundary particles");
  x.push_back(pos);
  u.push_back(Vec::Zero());
  mass.push_back(m);
  rho.push_back(density);
  sigma.push_back(stress);
  id.push_back(static_cast<std::int64_t>(size() - 1));
  normal.push_back(wall_normal);
  if (kind == Kind::material) {
    ++n_material;
    x0.push_back(pos);
    a.push_back(Vec::Zero());
    plastic_strain.push_back(0.0);
    eta.push_back(0.0);
    strain_rate_norm.push_back(0.0);
  }
}

namespace {
// Permute v through a scratch buffer of doubles (every field is an array of doubles or of 8-byte
// integers; operator new aligns the buffer for Eigen's fixed-size vectors).
template <class T>
void permute(std::vector<T>& v, const std::uint32_t* order, std::size_t n, std::vector<double>& scratch) {
  static_assert(sizeof(T) % sizeof(double) == 0 && alignof(T) <= 16);
  const std::size_t words = n * (sizeof(T) / sizeof(double));
  if (scratch.size() < words) scratch.resize(words);
  T* tmp = reinterpret_cast<T*>(scratch.data());
  for (std::size_t k = 0; k < n; ++k) tmp[k] = v[order[k]];
  std::copy(tmp, tmp + n, v.begin());
}
}  // namespace

void Particles::reorder(const std::vector<std::uint32_t>& order, std::vector<double>& scratch) {
  assert(order.size() == size());
  for (std::size_t k = 0; k < order.size(); ++k)
    if ((k < n_material) != (order[k] < n_material))
      throw Error("internal: reorder would mix material and boundary particles");
  const std::size_t n = order.size();
  permute(x, order.data(), n, scratch);
  permute(u, order.data(), n, scratch);
  permute(mass, order.data(), n, scratch);
  permute(rho, order.data(), n, scratch);
  permute(sigma, order.data(), n, scratch);
  permute(id, order.data(), n, scratch);
  permute(normal, order.data(), n, scratch);
  // The permutation maps the material range onto itself: its first n_material entries.
  permute(x0, order.data(), n_material, scratch);
  permute(a, order.data(), n_material, scratch);
  permute(plastic_strain, order.data(), n_material, scratch);
  permute(eta, order.data(), n_material, scratch);
  permute(strain_rate_norm, order.data(), n_material, scratch);
}

}  // namespace gransph
