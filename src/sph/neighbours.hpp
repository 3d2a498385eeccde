#pragma once
// Cell-linked-list neighbour search (METHOD.md §2): cells of the kernel support, rebuilt every
// step, then one compact neighbour list per particle (CSR) holding the neighbour index and the
// kernel gradient factor (dW/dr)/r, reused by every pair loop of the step.
// Particles [0, n_material) are material, the rest boundary. A material particle lists every
// neighbour; a boundary particle lists only material ones (all its sums need). Lists are built by
// each particle gathering in a fixed cell order, so they are the same for any thread count.
#include <cstdint>
#include <vector>

#include "core/types.hpp"
#include "sph/kernel.hpp"

namespace gransph {

class NeighbourList {
 public:
  void build(const std::vector<Vec>& x, std::size_t n_material, const Kernel& kernel);

  std::uint32_t begin(std::size_t i) const { return offset_[i]; }
  std::uint32_t end(std::size_t i) const { return offset_[i + 1]; }
  std::uint32_t j(std::uint32_t p) const { return j_[p]; }
  double F(std::uint32_t p) const { return F_[p]; }  // (dW/dr)/r of pair p
  std::size_t pairs() const { return j_.size(); }

  // Cell of each particle from the last build, and the particles sorted by cell: for reordering.
  const std::vector<std::uint32_t>& cell_order() const { return sorted_; }

 private:
  std::vector<std::uint32_t> offset_, j_;
  std::vector<double> F_;
  // cell list
  std::vector<std::uint32_t> cell_of_, cell_start_, sorted_;
  std::vector<std::uint32_t> count_;
};

}  // namespace gransph
