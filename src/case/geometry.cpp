#include "case/geometry.hpp"

#include <cmath>
#include <limits>

#include "case/release.hpp"

namespace gransph {

namespace {
constexpr double inf = std::numeric_limits<double>::infinity();

Tensor3 stress(double sigma_v, double k0) {
  Tensor3 s = Tensor3::Zero();
  s(1, 1) = sigma_v;
  s(0, 0) = s(2, 2) = k0 * sigma_v;
  return s;
}

// Lattice sites (i + ½, j + ½, k + ½) Δx; `k` is ignored in 2D.
template <int Dim>
Vec<Dim> site(double dx, double i, double j, double k = 0.0) {
  if constexpr (Dim == 2) return Vec<2>((i + 0.5) * dx, (j + 0.5) * dx);
  else return Vec<3>((i + 0.5) * dx, (j + 0.5) * dx, (k + 0.5) * dx);
}

template <int Dim>
Vec<Dim> unit(int axis, double sign) {
  Vec<Dim> n = Vec<Dim>::Zero();
  n[axis] = sign;
  return n;
}

// A site given relative to the bed (arc length, height[, across]), placed in the computational frame.
template <int Dim>
Vec<Dim> on_bed(const Bed& bed, Vec<Dim> x) {
  const Bed::P q = bed.place(x[0], x[1]);
  x[0] = q.x(), x[1] = q.y();
  return x;
}

// An in-plane direction of the bed (its normal, or its tangent along the walls) as a Vec<Dim>.
template <int Dim>
Vec<Dim> in_plane(const Bed::P& d) {
  Vec<Dim> v = Vec<Dim>::Zero();
  v[0] = d.x(), v[1] = d.y();
  return v;
}

// The lattice of a case: its spacing, a particle's mass, the dummy layers (enough to fill the
// kernel support), and the sites of the column (nw × nh) and across the bed (3D: nb slices, the box
// column's nd of them from slice k0).
struct Lattice {
  double dx, m;
  int layers, nw, nh, nb, nd, k0;
};

template <int Dim>
Lattice lattice_of(const Case& c) {
  Lattice l;
  l.dx = c.particle_spacing;
  l.m = c.density * std::pow(l.dx, Dim);
  l.layers = static_cast<int>(std::ceil(2.0 * c.smoothing_ratio - 1e-9));
  l.nw = static_cast<int>(std::lround(c.width / l.dx));
  l.nh = static_cast<int>(std::lround(c.height / l.dx));
  l.nb = Dim == 3 ? static_cast<int>(std::lround(c.bed_width / l.dx)) : 1;
  l.nd = Dim == 3 ? static_cast<int>(std::lround(c.depth / l.dx)) : 1;
  l.k0 = (l.nb - l.nd) / 2;
  return l;
}

// Simple shear: the block with its confining stress, framed by dummy layers that move with the
// prescribed field, so every material particle has a full kernel support (in 3D across too).
template <int Dim>
void add_shear_block(const Case& c, const Lattice& l, Domain& domain, Particles<Dim>& p) {
  const Tensor3 s0 = stress(-c.shear_pressure, c.shear_k0);
  const int nk = Dim == 3 ? l.nd : 1, kz = Dim == 3 ? 1 : 0, layers = l.layers;
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < l.nh; ++j)
      for (int i = 0; i < l.nw; ++i) p.add(site<Dim>(l.dx, i, j, k), l.m, c.density, s0, Kind::material);
  for (int k = -layers * kz; k < nk + layers * kz; ++k)
    for (int j = -layers; j < l.nh + layers; ++j)
      for (int i = -layers; i < l.nw + layers; ++i)
        if (i < 0 || i >= l.nw || j < 0 || j >= l.nh || k < 0 || k >= nk)
          p.add(site<Dim>(l.dx, i, j, k), l.m, c.density, s0, Kind::boundary);
  domain = {-layers * l.dx, (l.nw + layers) * l.dx, -layers * l.dx, -inf, inf, layers};
}

// The column with the K₀ geostatic stress, depth measured normal to the bed (g_n = g cos θ of the
// segment it stands on), its upslope face at column.position along the bed; a cylinder stands on
// the middle of the bed.
template <int Dim>
void add_column(const Case& c, const Bed& bed, const Lattice& l, Particles<Dim>& p) {
  using V = Vec<Dim>;
  const bool cylinder = c.column_shape == ColumnShape::cylinder;
  const double s_col = c.position, dx = l.dx;
  const Bed::P col_normal = bed.normal(s_col + 0.5 * c.width), col_tangent = bed.tangent(s_col + 0.5 * c.width);
  const V g = bed.gravity<Dim>(c.gravity);
  const double g_n = -(g[0] * col_normal.x() + g[1] * col_normal.y());
  // A periodic layer is an infinite slope: it starts in that slope's equilibrium, the shear
  // σ_tn = ρ g_t depth balancing gravity along the bed (docs/method.md M40); a column starts without.
  const double g_t = c.periodic ? g[0] * col_tangent.x() + g[1] * col_tangent.y() : 0.0;
  // The stress of the segment's frame in the computational frame (the first segment's: as it is).
  const bool rotated = bed.segment_index(s_col + 0.5 * c.width) != 0;
  auto geostatic = [&](double depth) {
    Tensor3 s0 = stress(-c.density * g_n * depth, c.k0);
    s0(0, 1) = s0(1, 0) = c.density * g_t * depth;
    if (rotated) {
      Tensor3 Q = Tensor3::Identity();
      Q(0, 0) = col_tangent.x(), Q(1, 0) = col_tangent.y(), Q(0, 1) = col_normal.x(), Q(1, 1) = col_normal.y();
      s0 = Q * s0 * Q.transpose();
    }
    return s0;
  };
  const auto [x_axis, z_axis] = cylinder_axis(c);
  const int i_first = cylinder ? static_cast<int>(std::floor((x_axis - c.radius) / dx)) : 0;
  const int i_last = cylinder ? static_cast<int>(std::ceil((x_axis + c.radius) / dx)) : l.nw;
  const int k_first = cylinder ? 0 : l.k0, k_last = cylinder ? l.nb : l.k0 + l.nd;
  for (int k = Dim == 3 ? k_first : 0; k < (Dim == 3 ? k_last : 1); ++k)
    for (int j = 0; j < l.nh; ++j)
      for (int i = i_first; i < i_last; ++i) {
        V x = site<Dim>(dx, i, j, k);  // (arc length, height[, across])
        if constexpr (Dim == 3)
          if (cylinder && std::hypot(x.x() - x_axis, x.z() - z_axis) > c.radius) continue;
        x[0] = s_col + x[0];
        p.add(on_bed(bed, x), l.m, c.density, geostatic(c.height - x.y()), Kind::material);
      }
}

// The bed: on each segment a lattice of its own, layers deep, from its start to its end (the first
// from site i_first, under the back wall, the last to bed.length or the front wall), slices
// [k_lo, k_hi) across. A site belongs to the segment it is nearest to (Bed::local), so that the
// layers of two segments neither overlap nor leave a gap at a kink; a site closer than 0.4 Δx to
// one already laid is left out. Returns the arc length where the last segment's layers end.
template <int Dim>
double add_bed(const Case& c, const Bed& bed, const Lattice& l, int i_first, int k_lo, int k_hi, Particles<Dim>& p) {
  using V = Vec<Dim>;
  const double dx = l.dx;
  const int layers = l.layers;
  double s_end = 0.0;
  std::size_t previous = p.size();  // the previous segment's sites: [previous, laid)
  for (std::size_t seg = 0; seg < bed.segments(); ++seg) {
    const bool last = seg + 1 == bed.segments();
    const double s0 = bed.segment_start(seg), len = bed.segment_length(seg);
    const int i_begin = seg == 0 ? i_first : -layers;
    const int i_end = !last ? static_cast<int>(std::ceil(len / dx)) + layers
                            : (c.front_wall ? l.nw + layers : static_cast<int>(std::lround(len / dx)));
    if (last) s_end = s0 + i_end * dx;
    const std::size_t laid = p.size();
    const V seg_normal = in_plane<Dim>(bed.normal(s0 + 0.5 * len));
    for (int k = k_lo; k < k_hi; ++k)
      for (int j = -layers; j < 0; ++j)
        for (int i = i_begin; i < i_end; ++i) {
          V x = site<Dim>(dx, i, j, k);
          x[0] = s0 + x[0];
          V at = x;
          const Bed::P q = bed.place_on(seg, x[0], x[1]);
          at[0] = q.x(), at[1] = q.y();
          if (bed.segments() > 1) {
            const BedPoint b = bed.local(at.x(), at.y());
            if (b.segment != seg || b.n < -layers * dx) continue;
            bool crowded = false;
            for (std::size_t q = previous; q < laid && !crowded; ++q)
              crowded = (p.x[q] - at).squaredNorm() < 0.16 * dx * dx;
            if (crowded) continue;
          }
          p.add(at, l.m, c.density, Tensor3::Zero(), Kind::boundary, seg_normal);
        }
    previous = laid;
  }
  return s_end;
}

// The walls above the bed, normal to its tangent at their foot: the back wall, the front wall, and
// in 3D the side walls along both edges of the bed.
template <int Dim>
void add_walls(const Case& c, const Bed& bed, const Lattice& l, bool back_wall, bool side_walls, int k_lo, int k_hi,
               Particles<Dim>& p) {
  using V = Vec<Dim>;
  const double dx = l.dx;
  const int layers = l.layers, nw = l.nw, nb = l.nb;
  const int nwall = static_cast<int>(std::ceil(c.wall_height / dx - 1e-9));
  const Tensor3 zero = Tensor3::Zero();
  const Bed::P t_front = bed.tangent(c.position + nw * dx);
  const V back_normal = in_plane<Dim>(bed.tangent(0.0));
  const V front_normal = in_plane<Dim>(Bed::P(0.0 - t_front.x(), 0.0 - t_front.y()));  // (as left_normal: +0)
  if (back_wall)
    for (int k = k_lo; k < k_hi; ++k)
      for (int j = 0; j < nwall; ++j)
        for (int i = -layers; i < 0; ++i)
          p.add(on_bed(bed, site<Dim>(dx, i, j, k)), l.m, c.density, zero, Kind::boundary, back_normal);
  if (c.front_wall)
    for (int k = k_lo; k < k_hi; ++k)
      for (int j = 0; j < nwall; ++j)
        for (int i = nw; i < nw + layers; ++i) {
          V x = site<Dim>(dx, i, j, k);
          x[0] = c.position + x[0];
          p.add(on_bed(bed, x), l.m, c.density, zero, Kind::boundary, front_normal);
        }
  if constexpr (Dim == 3) {
    const int i_wall_end = c.front_wall ? nw : static_cast<int>(std::lround(c.length / dx));
    if (side_walls)
      for (int side = 0; side < 2; ++side)
        for (int k = side ? nb : -layers; k < (side ? nb + layers : 0); ++k)
          for (int j = 0; j < nwall; ++j)
            for (int i = 0; i < i_wall_end; ++i)
              p.add(on_bed(bed, site<Dim>(dx, i, j, k)), l.m, c.density, zero, Kind::boundary,
                    unit<Dim>(2, side ? -1.0 : 1.0));
  }
}

}  // namespace

template <int Dim>
Particles<Dim> build_particles(const Case& c, const Bed& bed, Domain& domain, Particles<Dim> p) {
  if (const Surface* s = bed.surface()) return build_release<Dim>(c, *s, domain, std::move(p));  // a release on a DEM
  const Lattice l = lattice_of<Dim>(c);
  if (c.setup_kind == Setup::simple_shear) {
    add_shear_block(c, l, domain, p);
    return p;
  }
  add_column(c, bed, l, p);
  const bool back_wall = c.column_shape != ColumnShape::cylinder && c.back_wall;
  const bool side_walls = Dim == 3 && c.side_walls;
  const int bed_begin = back_wall ? -l.layers : 0;
  // Across: the bed's slices, widened under the side walls.
  const int k_lo = Dim == 3 ? (side_walls ? -l.layers : 0) : 0, k_hi = Dim == 3 ? (side_walls ? l.nb + l.layers : l.nb) : 1;
  const double s_end = add_bed(c, bed, l, bed_begin, k_lo, k_hi, p);
  add_walls(c, bed, l, back_wall, side_walls, k_lo, k_hi, p);
  const double zmin = Dim == 3 ? (side_walls ? -l.layers * l.dx : 0.0) : -inf;
  const double zmax = Dim == 3 ? (side_walls ? (l.nb + l.layers) * l.dx : l.nb * l.dx) : inf;
  domain = {bed_begin * l.dx, s_end, -l.layers * l.dx, zmin, zmax, l.layers};
  return p;
}

template Particles<2> build_particles<2>(const Case&, const Bed&, Domain&, Particles<2>);
template Particles<3> build_particles<3>(const Case&, const Bed&, Domain&, Particles<3>);

}  // namespace gransph
