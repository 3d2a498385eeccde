#include "sph/neighbours.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.hpp"

namespace gransph {

void NeighbourList::sort_cells(const std::vector<Vec>& x, double cell) {
  static_assert(dim == 2, "cell-list build is written for 2D");
  const std::size_t n = x.size();
  // Bounding box (min/max reductions are exact, so thread-count independent).
  double xmin = std::numeric_limits<double>::infinity(), ymin = xmin;
  double xmax = -xmin, ymax = -xmin;
  bool finite = true;
#pragma omp parallel for reduction(min : xmin, ymin) reduction(max : xmax, ymax) reduction(&& : finite)
  for (std::size_t i = 0; i < n; ++i) {
    finite = finite && x[i].allFinite();
    xmin = std::min(xmin, x[i].x());
    xmax = std::max(xmax, x[i].x());
    ymin = std::min(ymin, x[i].y());
    ymax = std::max(ymax, x[i].y());
  }
  if (!finite || (n > 0 && (!std::isfinite(xmin) || !std::isfinite(xmax) || !std::isfinite(ymin) ||
                            !std::isfinite(ymax))))
    throw SimulationError("neighbour search: a particle position is not finite");
  if (n == 0) xmin = xmax = ymin = ymax = 0.0;
  nx_ = static_cast<std::size_t>((xmax - xmin) / cell) + 1;
  ny_ = static_cast<std::size_t>((ymax - ymin) / cell) + 1;
  if (nx_ * ny_ > 64u * 1024u * 1024u)
    throw SimulationError("neighbour search: the particles span " + std::to_string(nx_) + " x " +
                          std::to_string(ny_) + " cells; a particle has flown far from the bulk");

  // Counting sort of particles into cells (stable: ascending index within a cell).
  const std::size_t nc = nx_ * ny_;
  cell_of_.resize(n);
  cell_start_.assign(nc + 1, 0);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const auto cx = static_cast<std::size_t>((x[i].x() - xmin) / cell);
    const auto cy = static_cast<std::size_t>((x[i].y() - ymin) / cell);
    cell_of_[i] = static_cast<std::uint32_t>(cy * nx_ + cx);
  }
  for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell_of_[i] + 1];
  for (std::size_t c = 0; c < nc; ++c) cell_start_[c + 1] += cell_start_[c];
  sorted_.resize(n);
  fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) sorted_[fill_[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
}

void NeighbourList::sort_into_cells(const std::vector<Vec>& x, const Kernel& kernel) {
  sort_cells(x, kernel.support() + skin_);
}

void NeighbourList::build_candidates(const std::vector<Vec>& x, std::size_t n_material, double radius) {
  const std::size_t n = x.size();
  sort_cells(x, radius);
  const double r2max = radius * radius;
  const std::size_t nx = nx_, ny = ny_;

  // Each particle visits its 3×3 cells: count, then fill, then order by index.
  auto visit = [&](std::size_t i, auto&& on_pair) {
    const std::size_t c = cell_of_[i];
    const std::size_t cx = c % nx, cy = c / nx;
    const bool boundary = i >= n_material;
    const Vec xi = x[i];
    for (std::size_t yy = (cy > 0 ? cy - 1 : 0); yy <= std::min(cy + 1, ny - 1); ++yy)
      for (std::size_t xx = (cx > 0 ? cx - 1 : 0); xx <= std::min(cx + 1, nx - 1); ++xx) {
        const std::size_t cc = yy * nx + xx;
        for (std::uint32_t k = cell_start_[cc]; k < cell_start_[cc + 1]; ++k) {
          const std::uint32_t jj = sorted_[k];
          if (jj == i || (boundary && jj >= n_material)) continue;
          if ((xi - x[jj]).squaredNorm() < r2max) on_pair(jj);
        }
      }
  };

  offset_.resize(n + 1);
  end_.resize(n);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t c = 0;
    visit(i, [&](std::uint32_t) { ++c; });
    end_[i] = c;
  }
  offset_[0] = 0;
  for (std::size_t i = 0; i < n; ++i) offset_[i + 1] = offset_[i] + end_[i];
  const std::size_t total = offset_[n];
  candidate_.resize(total);
  j_.resize(total);
  value_.resize(total);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t* const first = candidate_.data() + offset_[i];
    std::uint32_t* p = first;
    visit(i, [&](std::uint32_t jj) { *p++ = jj; });
    // Insertion sort: the row is a handful of ascending runs (one per cell).
    for (std::uint32_t* a = first + 1; a < p; ++a) {
      const std::uint32_t v = *a;
      std::uint32_t* b = a;
      for (; b > first && *(b - 1) > v; --b) *b = *(b - 1);
      *b = v;
    }
  }
  x_build_ = x;
  n_material_ = n_material;
  ++builds_;
}

void NeighbourList::refresh(const std::vector<Vec>& x, const Kernel& kernel, bool boundary_W) {
  const std::size_t n = x.size();
  const std::size_t first_W = boundary_W ? n_material_ : n;
  const double r2max = kernel.support() * kernel.support();
  std::size_t pairs = 0;
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : pairs)
  for (std::size_t i = 0; i < n; ++i) {
    const Vec xi = x[i];
    const bool want_W = i >= first_W;
    std::uint32_t p = offset_[i];
    for (std::uint32_t k = offset_[i]; k < offset_[i + 1]; ++k) {
      const std::uint32_t jj = candidate_[k];
      const double r2 = (xi - x[jj]).squaredNorm();
      if (r2 < r2max) {
        const double r = std::sqrt(r2);
        j_[p] = jj;
        value_[p] = want_W ? kernel.W(r) : kernel.gradient_factor(r);
        ++p;
      }
    }
    end_[i] = p;
    pairs += p - offset_[i];
  }
  pairs_ = pairs;
}

void NeighbourList::build(const std::vector<Vec>& x, std::size_t n_material, const Kernel& kernel) {
  build_candidates(x, n_material, kernel.support() + skin_);
  refresh(x, kernel, false);
}

bool NeighbourList::update(const std::vector<Vec>& x, std::size_t n_material, const Kernel& kernel,
                           bool rebuild) {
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
  refresh(x, kernel, true);
  return rebuild;
}

}  // namespace gransph
