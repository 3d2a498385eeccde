#include "particles/particles.hpp"

#include <cassert>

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
template <class T>
void permute(std::vector<T>& v, const std::vector<std::uint32_t>& order, std::vector<T>& scratch) {
  scratch.resize(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) scratch[k] = v[order[k]];
  std::copy(scratch.begin(), scratch.end(), v.begin());
}
template <class T>
void permute(std::vector<T>& v, const std::vector<std::uint32_t>& order) {
  std::vector<T> scratch;
  permute(v, order, scratch);
}
}  // namespace

void Particles::reorder(const std::vector<std::uint32_t>& order) {
  assert(order.size() == size());
  for (std::size_t k = 0; k < order.size(); ++k)
    if ((k < n_material) != (order[k] < n_material))
      throw Error("internal: reorder would mix material and boundary particles");
  permute(x, order);
  permute(u, order);
  permute(mass, order);
  permute(rho, order);
  permute(sigma, order);
  permute(id, order);
  permute(normal, order);
  const std::vector<std::uint32_t> material_order(order.begin(), order.begin() + n_material);
  permute(x0, material_order);
  permute(a, material_order);
  permute(plastic_strain, material_order);
  permute(eta, material_order);
  permute(strain_rate_norm, material_order);
}

}  // namespace gransph
