#include "diagnostics/diagnostics.hpp"
#include "reference/analytic.hpp"

#include <algorithm>
#include <cmath>


namespace gransph {

namespace {
// The coordinate the front is measured in: the arc length along the bed, or the distance from the axis.
template <int Dim>
double front_coordinate(const Bed& bed, const Vec<Dim>& x, const FrontGeometry& g) {
  const double s = bed.local<Dim>(x).s;
  if constexpr (Dim == 3)
    if (g.radial) return std::hypot(s - g.x_axis, x.z() - g.z_axis);
  return s;
}

// The bulk along the bed, [begin, end]: a particle belongs to it exactly when its coordinate lies
// in [begin, end] (the runs are intervals of the sorted coordinates).
template <int Dim>
BulkExtent bulk_extent(const Particles<Dim>& p, const Bed& bed, double gap, const FrontGeometry& g = {}) {
  return bulk_of(bulk_runs(p, bed, gap, g), gap);
}

constexpr double fixed_point_scale = 90;  // the kinetic energy's sum: integers of 2⁻⁹⁰ J
}  // namespace

template <int Dim>
std::vector<BulkRun> bulk_runs(const Particles<Dim>& p, const Bed& bed, double gap, const FrontGeometry& g) {
  std::vector<double> xs(p.n_material);
  for (std::size_t a = 0; a < p.n_material; ++a) xs[a] = front_coordinate<Dim>(bed, p.x[a], g);
  std::sort(xs.begin(), xs.end());
  std::vector<BulkRun> runs;
  std::size_t run_start = 0;
  for (std::size_t k = 1; k <= xs.size(); ++k)
    if (k == xs.size() || xs[k] - xs[k - 1] > gap) {
      runs.push_back({xs[run_start], xs[k - 1], static_cast<long>(k - run_start)});
      run_start = k;
    }
  return runs;
}

BulkExtent bulk_of(std::vector<BulkRun> runs, double gap) {
  if (runs.empty()) return {0.0, 0.0};
  // Two sets' runs that overlap or come within `gap` are one run of all the particles together.
  std::sort(runs.begin(), runs.end(), [](const BulkRun& a, const BulkRun& b) { return a.begin < b.begin; });
  std::vector<BulkRun> merged{runs.front()};
  for (std::size_t k = 1; k < runs.size(); ++k) {
    BulkRun& last = merged.back();
    if (runs[k].begin - last.end > gap) merged.push_back(runs[k]);
    else last.end = std::max(last.end, runs[k].end), last.count += runs[k].count;
  }
  const BulkRun* best = &merged.front();
  for (const BulkRun& r : merged)
    if (r.count > best->count) best = &r;
  return {best->begin, best->end};
}

StressFreeTest stress_free_test(const Material& m, double flowing_speed) { return {m, flowing_speed}; }

bool is_stress_free(const StressFreeTest& t, const Tensor3& sigma, double rho) {
  return t.material && t.material->is_stress_free(sigma, rho);
}

template <int Dim>
double front_position(const Particles<Dim>& p, const Bed& bed, double dx, double gap, const FrontGeometry& g) {
  return bulk_extent(p, bed, gap, g).end + 0.5 * dx;
}

template <int Dim>
FramePartial frame_partial(const Particles<Dim>& p, const Bed& bed, const BulkExtent& bulk, double dx,
                           const StressFreeTest& stress_free, const FrontGeometry& g) {
  FramePartial f;
  const double flowing2 = stress_free.flowing_speed * stress_free.flowing_speed;
  double hmax = 0.0;
  for (std::size_t a = 0; a < p.n_material; ++a) {
    const double v2 = p.u[a].squaredNorm();
    if (v2 > flowing2) ++f.flowing, f.flowing_stress_free += is_stress_free(stress_free, p.sigma[a], p.rho[a]) ? 1 : 0;
    f.kinetic_energy += static_cast<FixedPointSum>(std::nearbyint(std::ldexp(0.5 * p.mass[a] * v2, fixed_point_scale)));
    f.max_speed2 = std::max(f.max_speed2, v2);
    const double xf = front_coordinate<Dim>(bed, p.x[a], g);
    if (xf >= bulk.begin && xf <= bulk.end) f.bulk_max_speed2 = std::max(f.bulk_max_speed2, v2);
    if (xf <= bulk.end) hmax = std::max(hmax, bed.local<Dim>(p.x[a]).n + 0.5 * dx);
  }
  f.max_height = hmax;
  return f;
}

FrameDiagnostics frame_diagnostics(const FramePartial& all, const BulkExtent& bulk, const Bed& bed, double time,
                                   double dx, double initial_front, const FrontGeometry& g) {
  FrameDiagnostics d;
  d.time = time;
  d.front_position = bulk.end + 0.5 * dx;
  d.runout = d.front_position - initial_front;
  if (g.radial) {
    d.horizontal_travel = d.runout, d.travel_angle = d.runout > 0.0 ? 0.0 : NAN;
  } else if (bed.surface()) {
    // On a DEM the front's travel is measured in 3D, by the hazard maps (io/hazard_maps.hpp).
  } else {
    // World points of the fronts on the bed (rotations keep the origin's offset out of differences).
    const Eigen::Matrix2d R = bed.to_world().topLeftCorner<2, 2>();
    const Bed::P a = R * bed.place(initial_front, 0.0), b = R * bed.place(d.front_position, 0.0);
    d.horizontal_travel = b.x() - a.x();
    if (d.horizontal_travel > 0.0) d.travel_angle = std::atan2(a.y() - b.y(), d.horizontal_travel) / reference::degree;
  }
  d.kinetic_energy = std::ldexp(static_cast<double>(all.kinetic_energy), -static_cast<int>(fixed_point_scale));
  d.max_speed = std::sqrt(all.max_speed2);
  d.bulk_max_speed = std::sqrt(all.bulk_max_speed2);
  d.max_height = all.max_height;
  if (all.flowing > 0)
    d.stress_free_fraction = static_cast<double>(all.flowing_stress_free) / static_cast<double>(all.flowing);
  return d;
}

template <int Dim>
FrameDiagnostics measure(const Particles<Dim>& p, const Bed& bed, double time, double dx, double gap,
                         double initial_front, const StressFreeTest& stress_free, const FrontGeometry& g) {
  const BulkExtent bulk = bulk_extent(p, bed, gap, g);
  return frame_diagnostics(frame_partial(p, bed, bulk, dx, stress_free, g), bulk, bed, time, dx, initial_front, g);
}

template <int Dim>
ShearDiagnostics measure_shear(const Particles<Dim>& p, double shear_strain) {
  ShearDiagnostics d{shear_strain, 0, 0, 0, 0, 0, 0, 0};
  const double n = static_cast<double>(p.n_material);
  for (std::size_t a = 0; a < p.n_material; ++a) {
    const Tensor3& s = p.sigma[a];
    d.shear_stress += s(0, 1) / n;
    d.sigma_xx += s(0, 0) / n;
    d.sigma_yy += s(1, 1) / n;
    d.sigma_zz += s(2, 2) / n;
    const Invariants v = invariants(s);
    d.I1 += v.I1 / n;
    d.sqrt_J2 += std::sqrt(v.J2) / n;
    d.plastic_strain += p.plastic_strain[a] / n;
  }
  return d;
}

#define GRANSPH_DIAGNOSTICS(D)                                                                              \
  template double front_position(const Particles<D>&, const Bed&, double, double, const FrontGeometry&);  \
  template FrameDiagnostics measure(const Particles<D>&, const Bed&, double, double, double, double,           \
                                    const StressFreeTest&, const FrontGeometry&);                             \
  template ShearDiagnostics measure_shear(const Particles<D>&, double);                                        \
  template std::vector<BulkRun> bulk_runs(const Particles<D>&, const Bed&, double, const FrontGeometry&);    \
  template FramePartial frame_partial(const Particles<D>&, const Bed&, const BulkExtent&, double,           \
                                      const StressFreeTest&, const FrontGeometry&);
GRANSPH_DIAGNOSTICS(2)
GRANSPH_DIAGNOSTICS(3)
#undef GRANSPH_DIAGNOSTICS

}  // namespace gransph
