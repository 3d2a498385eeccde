#include "sph/neighbours.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace gransph {

void NeighbourList::build(const std::vector<Vec>& x, std::size_t n_material, const Kernel& kernel) {
  static_assert(dim == 2, "cell-list build is written for 2D");
  const std::size_t n = x.size();
  const double cell = kernel.support();
  const double r2max = cell * cell;

  // Bounding box (min/max reductions are exact, so thread-count independent).
  double xmin = std::numeric_limits<double>::infinity(), ymin = xmin;
  double xmax = -xmin, ymax = -xmin;
#pragma omp parallel for reduction(min : xmin, ymin) reduction(max : xmax, ymax)
  for (std::size_t i = 0; i < n; ++i) {
    xmin = std::min(xmin, x[i].x());
    xmax = std::max(xmax, x[i].x());
    ymin = std::min(ymin, x[i].y());
    ymax = std::max(ymax, x[i].y());
  }
  if (!std::isfinite(xmin) || !std::isfinite(xmax) || !std::isfinite(ymin) || !std::isfinite(ymax))
    throw SimulationError("neighbour search: a particle position is not finite");
  const auto nx = static_cast<std::size_t>((xmax - xmin) / cell) + 1;
  const auto ny = static_cast<std::size_t>((ymax - ymin) / cell) + 1;
  if (nx * ny > 64u * 1024u * 1024u)
    throw SimulationError("neighbour search: the particles span " + std::to_string(nx) + " x " +
                          std::to_string(ny) + " cells; a particle has flown far from the bulk");

  // Counting sort of particles into cells.
  cell_of_.resize(n);
  cell_start_.assign(nx * ny + 1, 0);
  bool finite = true;
#pragma omp parallel for reduction(&& : finite)
  for (std::size_t i = 0; i < n; ++i) finite = finite && x[i].allFinite();
  if (!finite) throw SimulationError("neighbour search: a particle position is not finite");
#pragma omp parallel for
  for (std::size_t i = 0; i < n; ++i) {
    const auto cx = static_cast<std::size_t>((x[i].x() - xmin) / cell);
    const auto cy = static_cast<std::size_t>((x[i].y() - ymin) / cell);
    cell_of_[i] = static_cast<std::uint32_t>(cy * nx + cx);
  }
  for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell_of_[i] + 1];
  for (std::size_t c = 0; c < nx * ny; ++c) cell_start_[c + 1] += cell_start_[c];
  sorted_.resize(n);
  {
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) sorted_[fill[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
  }

  // Each particle visits its 3×3 cells in a fixed order: count, then fill.
  auto visit = [&](std::size_t i, auto&& on_pair) {
    const std::size_t c = cell_of_[i];
    const std::size_t cx = c % nx, cy = c / nx;
    const bool boundary = i >= n_material;
    for (std::size_t yy = (cy > 0 ? cy - 1 : 0); yy <= std::min(cy + 1, ny - 1); ++yy)
      for (std::size_t xx = (cx > 0 ? cx - 1 : 0); xx <= std::min(cx + 1, nx - 1); ++xx) {
        const std::size_t cc = yy * nx + xx;
        for (std::uint32_t k = cell_start_[cc]; k < cell_start_[cc + 1]; ++k) {
          const std::uint32_t jj = sorted_[k];
          if (jj == i || (boundary && jj >= n_material)) continue;
          const Vec d = x[i] - x[jj];
          const double r2 = d.squaredNorm();
          if (r2 < r2max) on_pair(jj, r2);
        }
      }
  };

  count_.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t c = 0;
    visit(i, [&](std::uint32_t, double) { ++c; });
    count_[i] = c;
  }
  offset_.resize(n + 1);
  offset_[0] = 0;
  for (std::size_t i = 0; i < n; ++i) offset_[i + 1] = offset_[i] + count_[i];
  j_.resize(offset_[n]);
  F_.resize(offset_[n]);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t p = offset_[i];
    visit(i, [&](std::uint32_t jj, double r2) {
      j_[p] = jj;
      F_[p] = kernel.gradient_factor(std::sqrt(r2));
      ++p;
    });
  }
}

}  // namespace gransph
