// The deposit profile (diagnostics.hpp) from any split of the material over the ranks: every sum
// is an integer sum (fixed point), so neither the split nor the order of the terms changes a bit.
#include <algorithm>
#include <cmath>
#include <limits>

#include "diagnostics/diagnostics.hpp"

namespace gransph {

namespace {
constexpr double colour_scale = 72057594037927936.0;  // 2⁵⁶: the colour function in integers of 2⁻⁵⁶
constexpr int z_bits = 48;  // the mean z's sum in integers of 2⁻⁴⁸ m (|z| < 2¹⁴ m: bed.width ≤ 10⁴ m)

// An exact sum over the ranks of a 128-bit integer: as five limbs (four of 31 bits and the signed
// rest), each summed in 64 bits (no overflow below 2³² ranks), put back together.
FixedPointSum sum_over_ranks(FixedPointSum v, const ProfileReduce& reduce) {
  long limb[5];
  for (int k = 0; k < 4; ++k) limb[k] = static_cast<long>((v >> (31 * k)) & 0x7fffffff);
  limb[4] = static_cast<long>(v >> 124);
  reduce.sum(limb, 5);
  FixedPointSum s = 0;
  for (int k = 4; k >= 0; --k) s = s * (FixedPointSum{1} << 31) + limb[k];
  return s;
}

struct Source {
  double x, y, dz, V;
};

// The sources binned in cells of the kernel's support in (x, y), to sum only those within it.
class SourceCells {
 public:
  SourceCells(std::vector<Source> src, double support) : support_(support) {
    constexpr double inf = std::numeric_limits<double>::infinity();
    double x1 = -inf, y1 = -inf;
    for (const Source& s : src) x0_ = std::min(x0_, s.x), y0_ = std::min(y0_, s.y), x1 = std::max(x1, s.x), y1 = std::max(y1, s.y);
    if (src.empty()) return;
    nx_ = static_cast<long>((x1 - x0_) / support) + 1, ny_ = static_cast<long>((y1 - y0_) / support) + 1;
    start_.assign(nx_ * ny_ + 1, 0);
    for (const Source& s : src) ++start_[cell(s) + 1];
    for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    src_.resize(src.size());
    std::vector<long> at(start_.begin(), start_.end() - 1);
    for (const Source& s : src) src_[at[cell(s)]++] = s;
  }
  // Σ V_b W(|x − x_b|) over the sources, each term in integers of 2⁻⁵⁶.
  template <int Dim>
  long colour(double x, double y, const Kernel& W) const {
    if (src_.empty()) return 0;
    const long i0 = std::max(0L, index(x - support_, x0_)), i1 = std::min(nx_ - 1, index(x + support_, x0_));
    const long j0 = std::max(0L, index(y - support_, y0_)), j1 = std::min(ny_ - 1, index(y + support_, y0_));
    long sum = 0;
    for (long j = j0; j <= j1; ++j)
      for (long i = i0; i <= i1; ++i)
        for (long b = start_[j * nx_ + i]; b < start_[j * nx_ + i + 1]; ++b) {
          const Source& s = src_[b];
          const double r = Dim == 3 ? std::hypot(x - s.x, y - s.y, s.dz) : std::hypot(x - s.x, y - s.y);
          if (r < support_) sum += std::llround(s.V * W.W(r) * colour_scale);
        }
    return sum;
  }

 private:
  long index(double v, double v0) const { return static_cast<long>(std::floor((v - v0) / support_)); }
  long cell(const Source& s) const { return index(s.y, y0_) * nx_ + index(s.x, x0_); }
  double support_, x0_ = std::numeric_limits<double>::infinity(), y0_ = x0_;
  long nx_ = 0, ny_ = 0;
  std::vector<long> start_;
  std::vector<Source> src_;
};

// The colour function's sources: the particles from the back wall to the front `end`, and their
// mirror images across the bed (y = 0) and the back wall (x = 0) within the kernel's support; in
// 3D those within the support of the plane z = z_c.
template <int Dim>
std::vector<Source> sources_of(const Particles<Dim>& p, const Bed& bed, double end, double z_c, double support) {
  std::vector<Source> src;
  for (std::size_t a = 0; a < p.n_material; ++a) {
    const BedPoint b = bed.local(p.x[a].x(), p.x[a].y());
    const double x = b.s, y = b.n, V = p.mass[a] / p.rho[a];
    const double dz = Dim == 3 ? p.x[a][Dim - 1] - z_c : 0.0;
    if (x > end || x < 0.0 || std::abs(dz) >= support) continue;
    src.push_back({x, y, dz, V});
    if (y < support) src.push_back({x, -y, dz, V});
    if (x < support) src.push_back({-x, y, dz, V});
    if (x < support && y < support) src.push_back({-x, -y, dz, V});
  }
  return src;
}

// The material's mean z over the ranks (exact: a fixed-point sum).
template <int Dim>
double mean_z(const Particles<Dim>& p, const ProfileReduce& reduce) {
  FixedPointSum z = 0;
  for (std::size_t a = 0; a < p.n_material; ++a)
    z += std::llround(std::ldexp(p.x[a][Dim - 1], z_bits));
  long n = static_cast<long>(p.n_material);
  reduce.sum(&n, 1);
  z = sum_over_ranks(z, reduce);
  return n > 0 ? std::ldexp(static_cast<double>(z), -z_bits) / static_cast<double>(n) : 0.0;
}
}  // namespace

template <int Dim>
std::vector<ProfilePoint> deposit_profile(const Particles<Dim>& p, const Bed& bed, const Kernel& W, double dx,
                                          double gap, const ProfileReduce& reduce) {
  const double end = reduce.bulk(bulk_runs(p, bed, gap), gap).end, support = W.support();
  const double z_c = Dim == 3 ? mean_z(p, reduce) : 0.0;
  std::vector<Source> src = sources_of(p, bed, end, z_c, support);
  const double step_x = 0.5 * dx, step_y = 0.125 * dx;
  const auto n_x = static_cast<std::size_t>(std::floor((end + support) / step_x)) + 1;
  // Each column's highest source within the support of it (and one column more each side), over the ranks.
  constexpr double none = -std::numeric_limits<double>::infinity();
  std::vector<double> top(n_x + 1, none);  // top[n_x]: the highest of all (0 at least)
  top[n_x] = 0.0;
  for (const Source& s : src) {
    top[n_x] = std::max(top[n_x], s.y);
    const long k0 = std::max(0L, static_cast<long>(std::floor((s.x - support) / step_x)));
    const long k1 = std::min(static_cast<long>(n_x) - 1, static_cast<long>(std::ceil((s.x + support) / step_x)));
    for (long k = k0; k <= k1; ++k) top[k] = std::max(top[k], s.y);
  }
  reduce.max(top.data(), static_cast<int>(top.size()));
  const SourceCells cells(std::move(src), support);
  const auto n_y = static_cast<long>(std::ceil((top[n_x] + support) / step_y));
  // Down each column from a grid point above its sources' reach to the first inside the material
  // (c ≥ ½), blocks of grid points at a time, each block's sums over the ranks at once.
  std::vector<ProfilePoint> out(n_x);
  std::vector<long> next(n_x, -1), open;
  std::vector<double> c_above(n_x, 0.0);
  for (std::size_t k = 0; k < n_x; ++k) {
    out[k] = {static_cast<double>(k) * step_x, 0.0};
    if (top[k] == none) continue;  // no source within reach: no material
    next[k] = std::min(n_y, static_cast<long>(std::ceil((top[k] + support) / step_y)) + 1);
    open.push_back(static_cast<long>(k));
  }
  const long half = std::llround(0.5 * colour_scale);
  // (32 points, then twice as many each round, at most 2²² values a round unless 32 a column is more)
  for (long block = 32; !open.empty();) {
    std::vector<long> c(open.size() * block, 0);
    for (std::size_t o = 0; o < open.size(); ++o)
      for (long q = 0; q < block && next[open[o]] - q >= 0; ++q)
        c[o * block + q] = cells.colour<Dim>(out[open[o]].x, static_cast<double>(next[open[o]] - q) * step_y, W);
    reduce.sum(c.data(), static_cast<int>(c.size()));
    std::vector<long> still;
    for (std::size_t o = 0; o < open.size(); ++o) {
      const long k = open[o];
      bool done = false;
      for (long q = 0; q < block && !done && next[k] - q >= 0; ++q) {
        const long j = next[k] - q;
        const double y = static_cast<double>(j) * step_y, cj = static_cast<double>(c[o * block + q]) / colour_scale;
        if (c[o * block + q] >= half) {
          out[k].height = j == n_y ? y : y + step_y * (cj - 0.5) / (cj - c_above[k]);
          done = true;
        }
        c_above[k] = cj;
      }
      next[k] -= block;
      if (!done && next[k] >= 0) still.push_back(k);
    }
    open = std::move(still);
    if (!open.empty()) block = std::min(2 * block, std::max(32L, (1L << 22) / static_cast<long>(open.size())));
  }
  return out;
}

#define GRANSPH_DEPOSIT_PROFILE(D)                                                                         \
  template std::vector<ProfilePoint> deposit_profile(const Particles<D>&, const Bed&, const Kernel&, double, \
                                                     double, const ProfileReduce&);
GRANSPH_DEPOSIT_PROFILE(2)
GRANSPH_DEPOSIT_PROFILE(3)
#undef GRANSPH_DEPOSIT_PROFILE

}  // namespace gransph
