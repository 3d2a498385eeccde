#include "sph/neighbours.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>

#include "core/error.hpp"

namespace gransph {

template <int Dim>
void NeighbourList<Dim>::sort_cells(const std::vector<V>& x, double cell) {
  const std::size_t n = x.size();
  // Bounding box (min/max reductions are exact, so thread-count independent).
  V lo = V::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  bool finite = true;
#pragma omp parallel
  {
    V lo_t = lo, hi_t = hi;
    bool finite_t = true;
#pragma omp for schedule(static) nowait
    for (std::size_t i = 0; i < n; ++i) {
      finite_t = finite_t && x[i].allFinite();
      lo_t = lo_t.cwiseMin(x[i]);
      hi_t = hi_t.cwiseMax(x[i]);
    }
#pragma omp critical
    {
      lo = lo.cwiseMin(lo_t), hi = hi.cwiseMax(hi_t);
      finite = finite && finite_t;
    }
  }
  if (!finite || (n > 0 && !(lo.allFinite() && hi.allFinite())))
    throw SimulationError("neighbour search: a particle position is not finite");
  if (n == 0) lo.setZero(), hi.setZero();
  std::size_t nc = 1;
  std::string span;
  for (int k = 0; k < Dim; ++k) {
    cells_[k] = static_cast<std::size_t>((hi[k] - lo[k]) / cell) + 1;
    nc *= cells_[k];
    span += (k ? " x " : "") + std::to_string(cells_[k]);
  }
  if (nc > 64u * 1024u * 1024u)
    throw SimulationError("neighbour search: the particles span " + span +
                          " cells; a particle has flown far from the bulk");

  // Counting sort of particles into cells (stable: ascending index within a cell); the cell
  // index runs fastest along x.
  cell_of_.resize(n);
  cell_start_.assign(nc + 1, 0);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t c = 0;
    for (int k = Dim - 1; k >= 0; --k) c = c * cells_[k] + static_cast<std::size_t>((x[i][k] - lo[k]) / cell);
    cell_of_[i] = static_cast<std::uint32_t>(c);
  }
  for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell_of_[i] + 1];
  for (std::size_t c = 0; c < nc; ++c) cell_start_[c + 1] += cell_start_[c];
  sorted_.resize(n);
  fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) sorted_[fill_[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
}

template <int Dim>
void NeighbourList<Dim>::sort_into_cells(const std::vector<V>& x, const Kernel& kernel) {
  sort_cells(x, kernel.support() + skin_);
}

template <int Dim>
void NeighbourList<Dim>::build_candidates(const std::vector<V>& x, std::size_t n_material, double radius) {
  const std::size_t n = x.size();
  sort_cells(x, radius);
  const double r2max = radius * radius;

  // A particle's candidates: the particles of its 3^Dim cells within the radius.
  auto visit = [&](std::size_t i, auto&& on_pair) {
    std::array<std::size_t, Dim> c{}, first{}, last{};
    for (std::size_t k = 0, rest = cell_of_[i]; k < Dim; ++k) {
      c[k] = rest % cells_[k], rest /= cells_[k];
      first[k] = c[k] > 0 ? c[k] - 1 : 0;
      last[k] = std::min(c[k] + 1, cells_[k] - 1);
    }
    const bool boundary = i >= n_material;
    const V xi = x[i];
    auto scan = [&](std::size_t cc) {
      for (std::uint32_t k = cell_start_[cc]; k < cell_start_[cc + 1]; ++k) {
        const std::uint32_t jj = sorted_[k];
        if (jj == i || (boundary && jj >= n_material)) continue;
        if ((xi - x[jj]).squaredNorm() < r2max) on_pair(jj);
      }
    };
    if constexpr (Dim == 2) {
      for (std::size_t yy = first[1]; yy <= last[1]; ++yy)
        for (std::size_t xx = first[0]; xx <= last[0]; ++xx) scan(yy * cells_[0] + xx);
    } else {
      for (std::size_t zz = first[2]; zz <= last[2]; ++zz)
        for (std::size_t yy = first[1]; yy <= last[1]; ++yy)
          for (std::size_t xx = first[0]; xx <= last[0]; ++xx) scan((zz * cells_[1] + yy) * cells_[0] + xx);
    }
  };

  // One visit per particle. Rows are listed in chunks of rows (taken dynamically: boundary rows,
  // at the end, are cheaper), each chunk's rows one after another in a buffer of its own, each row
  // sorted there, and they stay there (row_candidates below). The buffers are kept from build to
  // build: a chunk holds much the same particles each time (they are reordered by cell).
  std::uint32_t occupancy = 0;  // the fullest cell: a row has at most 3^Dim times that
  for (std::size_t cc = 0; cc + 1 < cell_start_.size(); ++cc)
    occupancy = std::max(occupancy, cell_start_[cc + 1] - cell_start_[cc]);
  const std::size_t row_bound = occupancy * static_cast<std::size_t>(Dim == 2 ? 9 : 27);
  const std::size_t chunks = (n + chunk - 1) / chunk;
  offset_.resize(n + 1);
  end_.resize(n);
  rows_.resize(chunks);
  std::size_t total = 0;
#pragma omp parallel for schedule(dynamic, 1) reduction(+ : total)
  for (std::size_t c = 0; c < chunks; ++c) {
    std::vector<std::uint32_t>& buffer = rows_[c];
    const std::size_t last_row = std::min(n, (c + 1) * chunk);
    if (buffer.empty()) {
      // The first build (of this chunk): its candidates counted first, so that the buffer is made
      // once, to size, rather than grown.
      std::size_t count = 0;
      for (std::size_t i = c * chunk; i < last_row; ++i) visit(i, [&](std::uint32_t) { ++count; });
      buffer.reserve(count + count / 8 + row_bound);
    }
    std::size_t used = 0;
    for (std::size_t i = c * chunk; i < last_row; ++i) {
      if (buffer.size() < used + row_bound) {
        buffer.reserve(used + row_bound + buffer.size() / 4);  // (a quarter more: not std::vector's double)
        buffer.resize(used + row_bound);
      }
      std::uint32_t* const first = buffer.data() + used;
      std::uint32_t* p = first;
      visit(i, [&](std::uint32_t jj) { *p++ = jj; });
      // Insertion sort: the row is a handful of ascending runs (one per cell).
      for (std::uint32_t* a = first + 1; a < p; ++a) {
        const std::uint32_t v = *a;
        std::uint32_t* b = a;
        for (; b > first && *(b - 1) > v; --b) *b = *(b - 1);
        *b = v;
      }
      end_[i] = static_cast<std::uint32_t>(p - first);
      used += end_[i];
    }
    total += used;
  }
  // The in-support list's slots: a row's in the order of the rows.
  offset_[0] = 0;
  for (std::size_t i = 0; i < n; ++i) offset_[i + 1] = offset_[i] + end_[i];
  candidates_ = total;
  j_.resize(total);
  value_.resize(total);
  x_build_ = x;
  n_material_ = n_material;
  ++builds_;
}

template <int Dim>
void NeighbourList<Dim>::refresh(const std::vector<V>& x, const Kernel& kernel, bool boundary_W,
                                 const std::vector<double>* mass) {
  const std::size_t n = x.size(), n_material = n_material_;
  const std::size_t first_W = boundary_W ? n_material : n;
  const double r2max = kernel.support() * kernel.support(), W0 = kernel.W(0.0);
  wall_begin_.resize(n);
  mass_sum_.resize(mass ? n_material : 0);
  std::size_t pairs = 0;
  // Raw pointers: the stores to j and value would otherwise make the compiler reload the vectors'
  // data (they might alias) on every candidate.
  std::uint32_t* const j = j_.data();
  double* const value_of_pair = value_.data();
  const V* const xp = x.data();
  // Row i's in-support pairs with value(jj, r) each (a row of one kind: no test per pair); returns
  // their count.
  auto filter = [&, r2max, n_material](std::size_t i, auto&& value) {
    const V xi = xp[i];
    const std::uint32_t first = offset_[i], last = offset_[i + 1];
    const std::uint32_t* const candidate = row_candidates(i);
    std::uint32_t p = first, material = 0;
    for (std::uint32_t k = 0; k < last - first; ++k) {
      const std::uint32_t jj = candidate[k];
      const double r2 = (xi - xp[jj]).squaredNorm();
      if (r2 < r2max) {
        j[p] = jj;
        value_of_pair[p] = value(jj, std::sqrt(r2));
        ++p;
        material += jj < n_material;
      }
    }
    end_[i] = p;
    wall_begin_[i] = first + material;
    return p - first;
  };
  const double* const m = mass ? mass->data() : nullptr;
  // The kernel's type as a template argument: chosen once, not per pair. Each thread works with its
  // own copy of the kernel, which the stores cannot alias (no reload of h, norm per pair).
  auto rows = [&](auto type) {
    constexpr KernelType T = decltype(type)::value;
#pragma omp parallel reduction(+ : pairs)
    {
      const Kernel k = kernel;
#pragma omp for schedule(dynamic, 256)
      for (std::size_t i = 0; i < n; ++i) {
        if (i >= first_W) {
          pairs += filter(i, [&](std::uint32_t, double r) { return k.template W<T>(r); });
        } else if (m && i < n_material) {
          double sum = m[i] * W0;
          pairs += filter(i, [&](std::uint32_t jj, double r) {
            sum += m[jj] * k.template W<T>(r);
            return k.template gradient_factor<T>(r);
          });
          mass_sum_[i] = sum;
        } else {
          pairs += filter(i, [&](std::uint32_t, double r) { return k.template gradient_factor<T>(r); });
        }
      }
    }
  };
  if (kernel.type() == KernelType::cubic_spline) rows(std::integral_constant<KernelType, KernelType::cubic_spline>{});
  else rows(std::integral_constant<KernelType, KernelType::wendland_c2>{});
  pairs_ = pairs;
}

template <int Dim>
void NeighbourList<Dim>::build(const std::vector<V>& x, std::size_t n_material, const Kernel& kernel) {
  build_candidates(x, n_material, kernel.support() + skin_);
  refresh(x, kernel, false, nullptr);
}

template <int Dim>
bool NeighbourList<Dim>::update(const std::vector<V>& x, std::size_t n_material, const Kernel& kernel,
                                bool rebuild, const std::vector<double>* mass) {
  rebuild = rebuild || builds_ == 0 || x.size() != x_build_.size() || n_material != n_material_ || !(skin_ > 0.0);
  if (!rebuild) {
    // Rebuild once a particle moved skin/2 (less a margin for round-off in the distance tests):
    // until then every pair within the support is among the candidates.
    const double limit = 0.49 * skin_;
    double d2max = 0.0;
    const std::size_t n = x.size();
#pragma omp parallel for schedule(static) reduction(max : d2max)
    for (std::size_t i = 0; i < n; ++i) {
      const double d2 = (x[i] - x_build_[i]).squaredNorm();
      if (!(d2 < d2max)) d2max = std::isnan(d2) ? std::numeric_limits<double>::infinity() : d2;
    }
    rebuild = !(d2max < limit * limit);
  }
  if (rebuild) build_candidates(x, n_material, kernel.support() + skin_);
  refresh(x, kernel, true, mass);
  return rebuild;
}

template class NeighbourList<2>;
template class NeighbourList<3>;

}  // namespace gransph
