#pragma once
// Where each rank's particles lie: a binary tree of cuts over the ranks. The node of ranks [a, b)
// (b − a ≥ 2) is cut at one coordinate `at` along one axis into ranks [a, m), m = a + (b − a)/2,
// below it (x[axis] < at) and [m, b) at or above it; a leaf is one rank's region, a box.
// - Slabs: every cut along x (the computational frame's, along the bed), the node's `at` the edge
//   between ranks m − 1 and m: rank r owns edge_r ≤ x < edge_{r+1}, cut at once at the shares of
//   the weight over all ranks (one bisection of the x values for every edge together).
// - RCB (recursive coordinate bisection): level by level, each node's particles cut across their
//   longest extent (of the node's particles' bounding box over all ranks) at the node's share of
//   their weight, the shares of its ranks [a, m) over those of [a, b).
// Either way a cut is found without gathering positions: a bisection on the bits of the
// coordinate, one sum over the ranks per bit, of each cut's weight at or below its trial value.
// A particle within `halo` of a region along every axis (the region grown by `halo`, a box) is a
// ghost there: a particle's neighbours within the search radius, and the particles of its
// search-radius cell (parallel/slabs.hpp, rekey), are then all on its owner.
#include <string>
#include <vector>

#include "core/types.hpp"
#include "parallel/communicator.hpp"

namespace gransph {

enum class Decomposition { slabs, rcb };
// "slabs" | "rcb" (the case key parallel.decomposition); throws on anything else.
Decomposition decomposition_of(const std::string& name);
const char* name_of(Decomposition d);

template <int Dim>
class Cuts {
 public:
  using V = Vec<Dim>;
  Cuts(const Communicator& comm, Decomposition kind);

  // The owned particles' positions and weights on this rank (the ranks' together: every particle once).
  struct Owned {
    std::vector<V> x;
    std::vector<long> weight;
  };
  // All cuts anew, at `share` (per rank, summing to 1) of the weight. Collective.
  void cut(const Owned& owned, const std::vector<double>& share);
  // Slabs at these edges (size ranks + 1, −∞ … ∞; the set-up's survey).
  void set_slab_edges(const std::vector<double>& edges);

  int owner(const V& x) const;
  // f(rank) for every rank other than `me` whose region grown by `halo` along each axis holds x.
  template <class F>
  void near(const V& x, double halo, int me, F&& f) const {
    if (nodes_.empty()) return;
    near_from(0, x, halo, me, f);
  }
  Decomposition kind() const { return kind_; }

 private:
  struct Node {
    int lo, mid, hi;         // ranks [lo, mid) below the cut, [mid, hi) at or above it
    int below, above;        // child nodes (−1: a leaf, the rank lo or mid)
    int axis = 0;
    double at = 0.0;
  };
  int build(int lo, int hi, int depth);
  template <class F>
  void near_from(int n, const V& x, double halo, int me, F& f) const {
    const Node& node = nodes_[n];
    const double c = x[node.axis];
    if (c < node.at + halo) {
      if (node.below >= 0) near_from(node.below, x, halo, me, f);
      else if (node.lo != me) f(node.lo);
    }
    if (c >= node.at - halo) {
      if (node.above >= 0) near_from(node.above, x, halo, me, f);
      else if (node.mid != me) f(node.mid);
    }
  }
  void cut_slabs(const Owned& owned, const std::vector<double>& share);
  void cut_rcb(const Owned& owned, const std::vector<double>& share);
  // The nodes at each depth (root: 0), for RCB's level-by-level cut.
  std::vector<std::vector<int>> levels_;

  const Communicator& comm_;
  Decomposition kind_;
  std::vector<Node> nodes_;  // nodes_[0]: the root (none on one rank)
};

extern template class Cuts<2>;
extern template class Cuts<3>;

}  // namespace gransph
