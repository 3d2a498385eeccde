#pragma once
// Neighbour search (docs/method.md §2) as a Verlet list over a cell-linked list, in 2D or 3D.
//
// A build sorts the particles into cells of the search radius 2h + skin and lists, for each
// particle, every candidate within that radius, in ascending index. Each step `update` then
// filters the candidates by the current positions into the in-support list (|x_ab| < 2h, the
// same test a fresh build would make) with the kernel gradient factor F = (dW/dr)/r and W of each
// pair (or, with `update`, W for a boundary particle: see below); it rebuilds the candidates first when some particle moved ≥ skin/2 since the last build
// (then no pair can have entered the support unseen), when the particle count changed, or when
// asked to. So the in-support list and its order (ascending neighbour index) are a function of
// the current positions only, whenever the candidates were built: a run restarted from a
// checkpoint with a fresh build sums exactly as an uninterrupted one.
// Particles [0, n_material) are material, the rest boundary. A material particle lists every
// neighbour; a boundary particle lists only material ones (all its sums need). Every pass is a
// per-particle gather: the lists are the same for any thread count. As a row is ascending, a
// material particle's material neighbours come first, [begin, wall_begin), its boundary ones after,
// [wall_begin, end): a sum can run over the two parts in two loops in the same order, without a
// test per pair.
//
// A build lists every material row, but of the boundary only the rows with candidates — the
// transpose of the material rows' boundary candidates — and those that had candidates at the last
// build, so that a row emptied is seen empty once (boundary_rows()); every other row is empty
// (begin == end). With a static boundary (set_static_boundary: the boundary particles keep their
// positions unless the caller forces a build) the boundary's cells are kept and only the material
// is sorted again: a build and an update cost what the material and the boundary next to it cost,
// not the whole bed (a DEM's bed has fifty times the particles of its release). After the caller
// permutes or replaces particles it must force a build (`update`'s rebuild, or `build`).
#include <array>
#include <cstdint>
#include <vector>

#include "core/types.hpp"
#include "sph/kernel.hpp"

namespace gransph {

template <int Dim>
class NeighbourList {
  using V = Vec<Dim>;


 public:
  // Skin added to the search radius (m); 0 (default) rebuilds every update.
  void set_skin(double skin) { skin_ = skin; }
  double skin() const { return skin_; }
  // The boundary particles do not move unless a build is forced (see above); false by default.
  void set_static_boundary(bool on) { static_boundary_ = on; }

  // Fresh build of the candidates from x, then the in-support list.
  void build(const std::vector<V>& x, std::size_t n_material, const Kernel& kernel);
  // The in-support list for the current x, rebuilding the candidates if needed (see above).
  // Stores F for material particles and W for boundary ones (W(p), not F(p)): each needs only
  // that. `rebuild` forces a fresh build of the candidates. Returns whether it rebuilt.
  // With `mass`, also the kernel sum Σ_b m_b W_ab (b = a included, in ascending b after m_a W(0)) of
  // each material particle, the summation density: it needs the distances this pass has at hand.
  bool update(const std::vector<V>& x, std::size_t n_material, const Kernel& kernel, bool rebuild = false,
              const std::vector<double>* mass = nullptr);
  // Sort the particles into cells of the search radius only (no lists): for reordering.
  void sort_into_cells(const std::vector<V>& x, const Kernel& kernel);

  std::uint32_t begin(std::size_t i) const { return offset_[i]; }
  std::uint32_t end(std::size_t i) const { return end_[i]; }
  std::uint32_t wall_begin(std::size_t i) const { return wall_begin_[i]; }  // first boundary neighbour
  std::uint32_t j(std::uint32_t p) const { return j_[p]; }
  // (dW/dr)/r of pair p; after `update`, for material particles only
  double F(std::uint32_t p) const { return value_[p]; }
  // W of pair p, after `update`, for boundary particles only
  double W(std::uint32_t p) const { return value_[p]; }
  // Σ_b m_b W_ab of material particle i from the last `update` given the masses
  double mass_sum(std::size_t i) const { return mass_sum_[i]; }
  // The boundary rows the last build listed, ascending (after a forced build: every boundary row).
  // Any other row is empty. A pass over the boundary's rows need visit only these.
  const std::vector<std::uint32_t>& boundary_rows() const { return listed_; }
  std::size_t pairs() const { return pairs_; }       // in-support pairs
  std::size_t candidates() const { return candidates_; }
  long builds() const { return builds_; }

  // The particles sorted by cell (stable: ascending index within a cell) from the last build or
  // sort_into_cells: for reordering.
  const std::vector<std::uint32_t>& cell_order() const { return sorted_; }

  // Memory held per candidate pair and per particle (for the benchmark's accounting).
  static constexpr std::size_t bytes_per_pair = 2 * sizeof(std::uint32_t) + sizeof(double);
  static constexpr std::size_t bytes_per_particle = 8 * sizeof(std::uint32_t) + sizeof(V) + sizeof(double);

 private:
  void sort_cells(const std::vector<V>& x, double cell);
  // The build's cells: the grid (over every particle) and the boundary's cell lists; the
  // material's (clamped into the grid, which a static boundary keeps while the material moves: a
  // pair within the radius stays within one cell of each other per axis).
  void bin_boundary(const std::vector<V>& x, std::size_t n_material);
  void bin_material(const std::vector<V>& x, std::size_t n_material);
  std::uint32_t grid_cell(const V& x) const;
  template <class Fn>
  void around(std::uint32_t cell, Fn&& f) const;
  void build_candidates(const std::vector<V>& x, std::size_t n_material, double radius, bool forced);
  template <class Scan>
  void fill_rows(std::size_t n, Scan&& scan);
  void transpose_boundary_rows(std::size_t n, bool all);
  void assign_slots();
  void refresh(const std::vector<V>& x, const Kernel& kernel, bool boundary_W, const std::vector<double>* mass);
  // The row listed at position k: the material rows, then the listed boundary rows.
  std::size_t row_at(std::size_t k) const { return k < n_material_ ? k : listed_[k - n_material_]; }
  std::size_t listed_rows() const { return n_material_ + listed_.size(); }

  double skin_ = 0.0;
  bool static_boundary_ = false;
  long builds_ = 0;
  std::size_t n_material_ = 0, pairs_ = 0;
  // The candidates: the material rows in chunks of `chunk` rows, each chunk's rows one after
  // another in a buffer of its own, the listed boundary rows' in one; row i's from first_[i] there,
  // count_[i] of them.
  static constexpr std::size_t chunk = 256;
  std::vector<std::vector<std::uint32_t>> rows_;
  std::vector<std::uint32_t> boundary_candidates_;
  std::size_t candidates_ = 0;
  std::vector<std::uint32_t> count_, first_;
  // The in-support list (CSR over the candidates' slots: row i's at [offset_[i], end_[i]))
  std::vector<std::uint32_t> offset_, end_, wall_begin_, j_;
  std::vector<double> value_;     // F, or W for boundary particles after `update`
  std::vector<double> mass_sum_;  // Σ_b m_b W_ab per material particle
  std::vector<V> x_build_;  // positions at the last build (the material's only, with a static boundary)
  // The build's grid: cells of grid_size_ from grid_lo_, grid_cells_ along each axis; per cell the
  // material and the boundary particles in it, ascending (CSR).
  V grid_lo_ = V::Zero();
  double grid_size_ = 0.0;
  std::array<std::size_t, Dim> grid_cells_{};
  std::vector<std::uint32_t> m_start_, m_sorted_, m_cell_, b_start_, b_sorted_, b_cell_;
  std::vector<V> m_pos_, b_pos_;  // their positions, in that order
  std::uint32_t m_fullest_ = 0, b_fullest_ = 0;  // the most particles of a kind in a cell
  std::vector<std::uint8_t> flag_;  // scratch of transpose_boundary_rows
  std::vector<std::uint32_t> listed_, had_candidates_;  // listed boundary rows; those with candidates
  // cell list of sort_into_cells (the reorder's)
  std::array<std::size_t, Dim> cells_{};  // cells along each axis
  std::vector<std::uint32_t> cell_of_, cell_start_, sorted_, fill_;
};

extern template class NeighbourList<2>;
extern template class NeighbourList<3>;

}  // namespace gransph
