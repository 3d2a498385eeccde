#include "parallel/cuts.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "core/error.hpp"

namespace gransph {

Decomposition decomposition_of(const std::string& name) {
  if (name == "slabs") return Decomposition::slabs;
  if (name == "rcb") return Decomposition::rcb;
  throw Error("internal: parallel.decomposition \"" + name + "\"; allowed: \"slabs\", \"rcb\"");
}

const char* name_of(Decomposition d) { return d == Decomposition::slabs ? "slabs" : "rcb"; }

namespace {
constexpr std::uint64_t top_bit = std::uint64_t{1} << 63;

// Doubles as unsigned integers in the same order (flip the sign bit of positives, every bit of negatives).
std::uint64_t ordered(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b >> 63 ? ~b : b | top_bit;
}
// Its inverse; the largest value (no weight reached the target: every particle below the cut) is +∞.
double unordered(std::uint64_t v) {
  if (v == ~std::uint64_t{0}) return std::numeric_limits<double>::infinity();
  const std::uint64_t b = v >> 63 ? v & ~top_bit : ~v;
  double x;
  std::memcpy(&x, &b, sizeof x);
  return x;
}

// One cut's candidates on this rank: their coordinates (ordered) sorted, and the weight below each.
struct Column {
  std::vector<std::uint64_t> xs;
  std::vector<long> weight_to;  // the weight of xs[0 .. k)
  explicit Column(std::vector<std::pair<std::uint64_t, long>> points) {
    std::sort(points.begin(), points.end());
    xs.resize(points.size());
    weight_to.assign(points.size() + 1, 0);
    for (std::size_t k = 0; k < points.size(); ++k)
      xs[k] = points[k].first, weight_to[k + 1] = weight_to[k] + points[k].second;
  }
  long at_or_below(std::uint64_t v) const { return weight_to[std::upper_bound(xs.begin(), xs.end(), v) - xs.begin()]; }
};

// For each cut k the smallest coordinate v whose weight at or below it, over all ranks, exceeds
// target[k] (the cut: x < v below it): its bits from the highest down, one sum per bit.
std::vector<double> bisect(const Communicator& comm, const std::vector<const Column*>& column,
                           const std::vector<long>& target) {
  const std::size_t n = target.size();
  std::vector<std::uint64_t> v(n, 0);
  std::vector<long> count(n);
  for (int bit = 63; bit >= 0; --bit) {
    for (std::size_t k = 0; k < n; ++k)
      count[k] = column[k]->at_or_below(v[k] | ((std::uint64_t{1} << bit) - 1));  // the largest v with this bit 0
    comm.sum(count.data(), static_cast<int>(n));
    for (std::size_t k = 0; k < n; ++k)
      if (count[k] <= target[k]) v[k] |= std::uint64_t{1} << bit;  // not enough at or below: higher
  }
  std::vector<double> at(n);
  for (std::size_t k = 0; k < n; ++k) at[k] = unordered(v[k]);
  return at;
}
}  // namespace

template <int Dim>
Cuts<Dim>::Cuts(const Communicator& comm, Decomposition kind) : comm_(comm), kind_(kind) {
  if (comm.size() > 1) build(0, comm.size(), 0);
}

template <int Dim>
int Cuts<Dim>::build(int lo, int hi, int depth) {
  const int n = static_cast<int>(nodes_.size());
  const int mid = lo + (hi - lo) / 2;
  nodes_.push_back({lo, mid, hi, -1, -1});
  if (static_cast<int>(levels_.size()) <= depth) levels_.emplace_back();
  levels_[depth].push_back(n);
  if (mid - lo > 1) {
    const int below = build(lo, mid, depth + 1);
    nodes_[n].below = below;
  }
  if (hi - mid > 1) {
    const int above = build(mid, hi, depth + 1);
    nodes_[n].above = above;
  }
  return n;
}

template <int Dim>
int Cuts<Dim>::owner(const V& x) const {
  if (nodes_.empty()) return 0;
  for (int n = 0;;) {
    const Node& node = nodes_[n];
    const bool below = x[node.axis] < node.at;
    const int next = below ? node.below : node.above;
    if (next < 0) return below ? node.lo : node.mid;
    n = next;
  }
}

template <int Dim>
void Cuts<Dim>::set_slab_edges(const std::vector<double>& edges) {
  for (Node& node : nodes_) node.axis = 0, node.at = edges[node.mid];
}

template <int Dim>
void Cuts<Dim>::cut(const Owned& owned, const std::vector<double>& share) {
  if (nodes_.empty()) return;
  if (kind_ == Decomposition::slabs) cut_slabs(owned, share);
  else cut_rcb(owned, share);
}

template <int Dim>
void Cuts<Dim>::cut_slabs(const Owned& owned, const std::vector<double>& share) {
  std::vector<std::pair<std::uint64_t, long>> points(owned.x.size());
  for (std::size_t i = 0; i < points.size(); ++i) points[i] = {ordered(owned.x[i][0]), owned.weight[i]};
  const Column column(std::move(points));
  const int ranks = comm_.size();
  const long n = comm_.sum(column.weight_to.back());
  // Edge r at the weight of ranks 0 … r − 1's shares.
  std::vector<long> target(ranks - 1);
  double cumulative = 0.0;
  for (int r = 1; r < ranks; ++r) {
    cumulative += share[r - 1];
    target[r - 1] = std::min(n, static_cast<long>(std::llround(cumulative * static_cast<double>(n))));
  }
  const std::vector<double> edge = bisect(comm_, std::vector<const Column*>(ranks - 1, &column), target);
  std::vector<double> edges(ranks + 1, 0.0);
  for (int r = 1; r < ranks; ++r) edges[r] = edge[r - 1];
  set_slab_edges(edges);
}

template <int Dim>
void Cuts<Dim>::cut_rcb(const Owned& owned, const std::vector<double>& share) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  std::vector<int> node_of(owned.x.size(), 0);  // each particle's node at the level being cut (−1: in a leaf)
  for (const std::vector<int>& level : levels_) {
    const std::size_t n = level.size();
    std::vector<int> slot(nodes_.size(), -1);  // a node's place in this level
    for (std::size_t k = 0; k < n; ++k) slot[level[k]] = static_cast<int>(k);
    // Each node's bounding box (as maxima of −low and high) and weight over all ranks.
    std::vector<double> box(n * 2 * Dim, -inf);
    std::vector<long> weight(n, 0);
    for (std::size_t i = 0; i < owned.x.size(); ++i) {
      if (node_of[i] < 0) continue;
      const int k = slot[node_of[i]];
      for (int a = 0; a < Dim; ++a) {
        box[(2 * k) * Dim + a] = std::max(box[(2 * k) * Dim + a], -owned.x[i][a]);
        box[(2 * k + 1) * Dim + a] = std::max(box[(2 * k + 1) * Dim + a], owned.x[i][a]);
      }
      weight[k] += owned.weight[i];
    }
    comm_.max(box.data(), static_cast<int>(box.size()));
    comm_.sum(weight.data(), static_cast<int>(n));
    // Across the longest extent (the lowest axis of equal ones; an empty node: x), at its ranks' share.
    std::vector<long> target(n);
    for (std::size_t k = 0; k < n; ++k) {
      Node& node = nodes_[level[k]];
      double longest = -inf;
      node.axis = 0;
      for (int a = 0; a < Dim; ++a) {
        const double extent = box[(2 * k + 1) * Dim + a] + box[(2 * k) * Dim + a];
        if (extent > longest) longest = extent, node.axis = a;
      }
      double below = 0.0, all = 0.0;
      for (int r = node.lo; r < node.hi; ++r) (r < node.mid ? below : all) += share[r];
      all += below;
      const double f = all > 0 ? below / all : 0.5;
      target[k] = std::clamp(static_cast<long>(std::llround(f * static_cast<double>(weight[k]))), 0L, weight[k]);
    }
    std::vector<std::vector<std::pair<std::uint64_t, long>>> points(n);
    for (std::size_t i = 0; i < owned.x.size(); ++i) {
      if (node_of[i] < 0) continue;
      const int k = slot[node_of[i]];
      points[k].emplace_back(ordered(owned.x[i][nodes_[node_of[i]].axis]), owned.weight[i]);
    }
    std::vector<Column> columns;
    columns.reserve(n);
    for (auto& q : points) columns.emplace_back(std::move(q));
    std::vector<const Column*> column(n);
    for (std::size_t k = 0; k < n; ++k) column[k] = &columns[k];
    const std::vector<double> at = bisect(comm_, column, target);
    for (std::size_t k = 0; k < n; ++k) nodes_[level[k]].at = at[k];
    for (std::size_t i = 0; i < owned.x.size(); ++i) {
      if (node_of[i] < 0) continue;
      const Node& node = nodes_[node_of[i]];
      node_of[i] = owned.x[i][node.axis] < node.at ? node.below : node.above;
    }
  }
}

template class Cuts<2>;
template class Cuts<3>;

}  // namespace gransph
