#include "io/frame_output.hpp"

#include <cmath>
#include <system_error>
#include <tuple>

#include <fmt/format.h>
#include <omp.h>

#include "case/geometry.hpp"
#include "core/error.hpp"
#include "io/atomic_file.hpp"

namespace gransph {

namespace fs = std::filesystem;

namespace {
std::string piece_name(const std::string& frame, int rank) { return fmt::format("{}_{}.vtu", frame, rank); }

FrontGeometry front_geometry_of(const Case& c, int dim) {
  FrontGeometry g;
  if (dim == 3 && c.column_shape == ColumnShape::cylinder) {
    g.radial = true;
    std::tie(g.x_axis, g.z_axis) = cylinder_axis(c);
  }
  return g;
}
}  // namespace

template <int Dim>
FrameOutput<Dim>::FrameOutput(const Case& c, const fs::path& dir, const Particles<Dim>& initial, const Kernel& W,
                              const Material& material)
    : FrameOutput(c, dir, W, material) {
  initial_front_ = front_position(initial, *bed_, dx_, gap_, front_geometry_);
  start_hazard_maps(c, initial, {});
}

template <int Dim>
FrameOutput<Dim>::FrameOutput(const Case& c, const fs::path& dir, const Kernel& W, const Material& material)
    : dir_(dir),
      name_(c.name),
      dx_(c.particle_spacing),
      gap_(W.support()),
      bed_(bed_of(c)),
      shear_rate_(c.shear_rate),
      simple_shear_(c.setup_kind == Setup::simple_shear),
      front_geometry_(front_geometry_of(c, Dim)),
      initial_front_(0.0),
      // Flowing: faster than twice the speed the case calls rest, so that particles jittering
      // about rest do not count and the flowing set empties as the run comes to rest.
      stress_free_(stress_free_test(material, 2.0 * c.rest_speed)),
      pvd_(dir / (c.name + ".pvd")) {}  // (on a DEM the hazard maps need the initial particles: above)

template <int Dim>
void FrameOutput<Dim>::start_hazard_maps(const Case& c, const Particles<Dim>& owned, const ProfileReduce& reduce) {
  if constexpr (Dim == 3)
    if (const Surface* s = bed_->surface()) hazard_ = std::make_unique<HazardMaps>(*s, dx_, owned, c.release_volume, reduce);
}

template <int Dim>
std::optional<HazardMaps::Travel> FrameOutput<Dim>::sample_hazard_maps(const Particles<Dim>& owned, double time,
                                                                       const BulkExtent& bulk, const ProfileReduce& reduce) {
  if constexpr (Dim == 3)
    if (hazard_) return hazard_->sample(owned, time, bulk.begin, bulk.end, reduce);
  return std::nullopt;
}

template <int Dim>
void FrameOutput<Dim>::continue_from(const Checkpoint<Dim>& ck) {
  pvd_ = PvdFile(dir_ / (name_ + ".pvd"), ck.pvd_frames);
  diagnostics_csv_ = ck.diagnostics_csv;
  shear_csv_ = ck.shear_csv;
  frames_ = ck.frames;
  if (!hazard_) return;
  if (ck.hazard_maps.empty()) throw Error("the checkpoint holds no hazard maps, and this case is on a DEM");
  hazard_->restore(ck.hazard_maps);
}

template <int Dim>
void FrameOutput<Dim>::rewrite() const {
  pvd_.write();
  write_file_atomically(dir_ / "diagnostics.csv", diagnostics_csv_);
  if (simple_shear_) write_file_atomically(dir_ / "shear.csv", shear_csv_);
}

template <int Dim>
void FrameOutput<Dim>::write_piece(const Particles<Dim>& owned, double time, int rank) {
  const double t0 = omp_get_wtime();
  const std::string frame = fmt::format("{}_{:06d}", name_, frames_);
  const fs::path folder = dir_ / "frames" / frame;
  std::error_code ec;
  fs::create_directories(folder, ec);  // by whichever rank comes first
  if (ec && !fs::is_directory(folder)) throw Error("cannot create the folder " + folder.string() + ": " + ec.message());
  write_vtu(folder / piece_name(frame, rank), owned, {time, dx_, *bed_});
  seconds_ += omp_get_wtime() - t0;
}

template <int Dim>
FrameDiagnostics FrameOutput<Dim>::write(const Particles<Dim>& p, double time, int pieces) {
  const double t0 = omp_get_wtime();
  if (pieces > 0) {
    write_pvtu_of_pieces(time, pieces);
  } else {
    const std::string frame = fmt::format("{}_{:06d}", name_, frames_);
    write_vtu(dir_ / "frames" / (frame + ".vtu"), p, {time, dx_, *bed_});
    pvd_.add(time, "frames/" + frame + ".vtu");
  }
  FrameDiagnostics d = measure(p, *bed_, time, dx_, gap_, initial_front_, stress_free_, front_geometry_);
  if constexpr (Dim == 3)
    if (hazard_) {
      // On a DEM the travel is the 3D one, from the release's crown (io/hazard_maps.hpp).
      const BulkExtent bulk = gransph::bulk_of(gransph::bulk_runs(p, *bed_, gap_, front_geometry_), gap_);
      const HazardMaps::Travel t = hazard_->sample(p, time, bulk.begin, bulk.end);
      d.horizontal_travel = t.horizontal, d.travel_angle = t.angle;
    }
  append_row(d);
  if (simple_shear_) {
    const ShearDiagnostics s = measure_shear(p, shear_rate_ * time);
    shear_csv_ += fmt::format("{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", time, s.shear_strain,
                          s.shear_stress, s.sigma_xx, s.sigma_yy, s.sigma_zz, s.I1, s.sqrt_J2, s.plastic_strain);
    write_file_atomically(dir_ / "shear.csv", shear_csv_);
  }
  ++frames_;
  seconds_ += omp_get_wtime() - t0;
  return d;
}

template <int Dim>
void FrameOutput<Dim>::write_pvtu_of_pieces(double time, int pieces) {
  const std::string frame = fmt::format("{}_{:06d}", name_, frames_);
  std::vector<std::string> files;
  for (int r = 0; r < pieces; ++r) files.push_back(frame + "/" + piece_name(frame, r));
  write_pvtu<Dim>(dir_ / "frames" / (frame + ".pvtu"), {time, dx_, *bed_}, files);
  pvd_.add(time, "frames/" + frame + ".pvtu");
}

template <int Dim>
void FrameOutput<Dim>::append_row(const FrameDiagnostics& d) {
  // stress_free_fraction: an empty cell when nothing flows (undefined, not 0)
  const std::string sf = std::isnan(d.stress_free_fraction) ? "" : fmt::format("{:.6g}", d.stress_free_fraction);
  const std::string angle = std::isnan(d.travel_angle) ? "" : fmt::format("{:.6g}", d.travel_angle);
  diagnostics_csv_ += fmt::format("{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{},{:.9g},{}\n", d.time,
                                  d.front_position, d.runout, d.max_speed, d.bulk_max_speed, d.kinetic_energy,
                                  d.max_height, sf, d.horizontal_travel, angle);
  write_file_atomically(dir_ / "diagnostics.csv", diagnostics_csv_);
}

template <int Dim>
std::vector<BulkRun> FrameOutput<Dim>::bulk_runs(const Particles<Dim>& owned) const {
  return gransph::bulk_runs(owned, *bed_, gap_, front_geometry_);
}

template <int Dim>
BulkExtent FrameOutput<Dim>::bulk_of(std::vector<BulkRun> runs) const {
  return gransph::bulk_of(std::move(runs), gap_);
}

template <int Dim>
FramePartial FrameOutput<Dim>::partial(const Particles<Dim>& owned, const BulkExtent& bulk) const {
  return frame_partial(owned, *bed_, bulk, dx_, stress_free_, front_geometry_);
}

template <int Dim>
FrameDiagnostics FrameOutput<Dim>::diagnostics(const FramePartial& all, const BulkExtent& bulk, double time) const {
  return frame_diagnostics(all, bulk, *bed_, time, dx_, initial_front_, front_geometry_);
}

template <int Dim>
FrameDiagnostics FrameOutput<Dim>::write_measured(const FrameDiagnostics& d, int pieces) {
  const double t0 = omp_get_wtime();
  write_pvtu_of_pieces(d.time, pieces);
  append_row(d);
  ++frames_;
  seconds_ += omp_get_wtime() - t0;
  return d;
}

template <int Dim>
void FrameOutput<Dim>::write_deposit_profile(const Particles<Dim>& p, const Kernel& W, const ProfileReduce& reduce,
                                             bool write) const {
  const bool profiled = !simple_shear_ && !bed_->surface();  // (on a DEM: the hazard maps)
  std::vector<ProfilePoint> points;
  if (profiled) points = deposit_profile(p, *bed_, W, dx_, gap_, reduce);  // (every rank: collective)
  if (!write) return;
  if (hazard_) hazard_->write(dir_ / "maps");
  if (!profiled) return;
  std::string profile = "x,height\n";
  for (const auto& q : points) profile += fmt::format("{:.9g},{:.9g}\n", q.x, q.height);
  write_file_atomically(dir_ / "deposit_profile.csv", profile);
}

template class FrameOutput<2>;
template class FrameOutput<3>;

}  // namespace gransph
