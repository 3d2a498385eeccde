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
}  // namespace

template <int Dim>
Particles<Dim> build_particles(const Case& c, const Bed& bed, Domain& domain, Particles<Dim> p) {
  if (const Surface* s = bed.surface()) return build_release<Dim>(c, *s, domain, std::move(p));  // a release on a DEM
  using V = Vec<Dim>;
  const double dx = c.particle_spacing;
  const double m = c.density * std::pow(dx, Dim);
  const int layers = static_cast<int>(std::ceil(2.0 * c.smoothing_ratio - 1e-9));
  const int nw = static_cast<int>(std::lround(c.width / dx));
  const int nh = static_cast<int>(std::lround(c.height / dx));
  // Across (3D): the slices k of the bed [0, nb), and of the box column [k0, k0 + nd).
  const int nb = Dim == 3 ? static_cast<int>(std::lround(c.bed_width / dx)) : 1;
  const int nd = Dim == 3 ? static_cast<int>(std::lround(c.depth / dx)) : 1;
  const int k0 = (nb - nd) / 2;
  const int kz = Dim == 3 ? 1 : 0;  // 0 in 2D: the k loops below run once
  const Tensor3 zero = Tensor3::Zero();

  if (c.setup_kind == Setup::simple_shear) {
    const Tensor3 s0 = stress(-c.shear_pressure, c.shear_k0);
    const int nk = Dim == 3 ? nd : 1;
    for (int k = 0; k < nk; ++k)
      for (int j = 0; j < nh; ++j)
        for (int i = 0; i < nw; ++i) p.add(site<Dim>(dx, i, j, k), m, c.density, s0, Kind::material);
    // A frame of dummy particles that moves with the prescribed field, so every material
    // particle has a full kernel support (in 3D the frame wraps the block across too).
    for (int k = -layers * kz; k < nk + layers * kz; ++k)
      for (int j = -layers; j < nh + layers; ++j)
        for (int i = -layers; i < nw + layers; ++i)
          if (i < 0 || i >= nw || j < 0 || j >= nh || k < 0 || k >= nk)
            p.add(site<Dim>(dx, i, j, k), m, c.density, s0, Kind::boundary);
    domain = {-layers * dx, (nw + layers) * dx, -layers * dx, -inf, inf, layers};
    return p;
  }

  // Column with the K₀ geostatic stress, depth measured normal to the bed (g_n = g cos θ of the
  // segment it stands on), its upslope face at column.position along the bed.
  const bool cylinder = c.column_shape == ColumnShape::cylinder;
  const double s_col = c.position;
  const Bed::P col_normal = bed.normal(s_col + 0.5 * c.width), col_tangent = bed.tangent(s_col + 0.5 * c.width);
  const V g = bed.gravity<Dim>(c.gravity);
  const double g_n = -(g[0] * col_normal.x() + g[1] * col_normal.y());
  // The stress of the segment's frame in the computational frame (the first segment's: as it is).
  const bool rotated = bed.segment_index(s_col + 0.5 * c.width) != 0;
  auto geostatic = [&](double depth) {
    Tensor3 s0 = stress(-c.density * g_n * depth, c.k0);
    if (rotated) {
      Tensor3 Q = Tensor3::Identity();
      Q(0, 0) = col_tangent.x(), Q(1, 0) = col_tangent.y(), Q(0, 1) = col_normal.x(), Q(1, 1) = col_normal.y();
      s0 = Q * s0 * Q.transpose();
    }
    return s0;
  };
  // The cylinder's axis: the middle of the bed; the box starts at column.position.
  const auto [x_axis, z_axis] = cylinder_axis(c);
  const int i_first = cylinder ? static_cast<int>(std::floor((x_axis - c.radius) / dx)) : 0;
  const int i_last = cylinder ? static_cast<int>(std::ceil((x_axis + c.radius) / dx)) : nw;
  const int k_first = cylinder ? 0 : k0, k_last = cylinder ? nb : k0 + nd;
  for (int k = Dim == 3 ? k_first : 0; k < (Dim == 3 ? k_last : 1); ++k)
    for (int j = 0; j < nh; ++j)
      for (int i = i_first; i < i_last; ++i) {
        V x = site<Dim>(dx, i, j, k);  // (arc length, height[, across])
        if constexpr (Dim == 3)
          if (cylinder && std::hypot(x.x() - x_axis, x.z() - z_axis) > c.radius) continue;
        x[0] = s_col + x[0];
        p.add(on_bed(bed, x), m, c.density, geostatic(c.height - x.y()), Kind::material);
      }
  const int nwall = static_cast<int>(std::ceil(c.wall_height / dx - 1e-9));
  const bool back_wall = !cylinder && c.back_wall;
  const bool side_walls = Dim == 3 && c.side_walls;
  const int bed_begin = back_wall ? -layers : 0;
  // Across: the bed's slices, widened under the side walls.
  const int k_lo = Dim == 3 ? (side_walls ? -layers : 0) : 0, k_hi = Dim == 3 ? (side_walls ? nb + layers : nb) : 1;
  // The bed: on each segment a lattice of its own, layers deep, from its start to its end (the
  // first from under the back wall, the last to bed.length or the front wall). A site belongs to
  // the segment it is nearest to (Bed::local), so that the layers of two segments neither overlap
  // nor leave a gap at a kink; a site closer than 0.4 Δx to one already laid is left out.
  double s_end = 0.0;
  std::size_t previous = p.size();  // the previous segment's sites: [previous, laid)
  for (std::size_t seg = 0; seg < bed.segments(); ++seg) {
    const bool last = seg + 1 == bed.segments();
    const double s0 = bed.segment_start(seg), len = bed.segment_length(seg);
    const int i_begin = seg == 0 ? bed_begin : -layers;
    const int i_end = !last ? static_cast<int>(std::ceil(len / dx)) + layers
                            : (c.front_wall ? nw + layers : static_cast<int>(std::lround(len / dx)));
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
          p.add(at, m, c.density, zero, Kind::boundary, seg_normal);
        }
    previous = laid;
  }
  // The walls above the bed, normal to its tangent at their foot.
  const Bed::P t_front = bed.tangent(s_col + nw * dx);
  const V back_normal = in_plane<Dim>(bed.tangent(0.0));
  const V front_normal = in_plane<Dim>(Bed::P(0.0 - t_front.x(), 0.0 - t_front.y()));  // (as left_normal: +0)
  if (back_wall)
    for (int k = k_lo; k < k_hi; ++k)
      for (int j = 0; j < nwall; ++j)
        for (int i = -layers; i < 0; ++i)
          p.add(on_bed(bed, site<Dim>(dx, i, j, k)), m, c.density, zero, Kind::boundary, back_normal);
  if (c.front_wall)
    for (int k = k_lo; k < k_hi; ++k)
      for (int j = 0; j < nwall; ++j)
        for (int i = nw; i < nw + layers; ++i) {
          V x = site<Dim>(dx, i, j, k);
          x[0] = s_col + x[0];
          p.add(on_bed(bed, x), m, c.density, zero, Kind::boundary, front_normal);
        }
  if constexpr (Dim == 3) {
    const int i_wall_end = c.front_wall ? nw : static_cast<int>(std::lround(c.length / dx));
    if (side_walls)
      for (int side = 0; side < 2; ++side)
        for (int k = side ? nb : -layers; k < (side ? nb + layers : 0); ++k)
          for (int j = 0; j < nwall; ++j)
            for (int i = 0; i < i_wall_end; ++i)
              p.add(on_bed(bed, site<Dim>(dx, i, j, k)), m, c.density, zero, Kind::boundary,
                    unit<Dim>(2, side ? -1.0 : 1.0));
  }
  const double zmin = Dim == 3 ? (side_walls ? -layers * dx : 0.0) : -inf;
  const double zmax = Dim == 3 ? (side_walls ? (nb + layers) * dx : nb * dx) : inf;
  domain = {bed_begin * dx, s_end, -layers * dx, zmin, zmax, layers};
  return p;
}

template Particles<2> build_particles<2>(const Case&, const Bed&, Domain&, Particles<2>);
template Particles<3> build_particles<3>(const Case&, const Bed&, Domain&, Particles<3>);

}  // namespace gransph
