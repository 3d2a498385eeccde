#pragma once
// The frames of a run: at every output time a VTU in frames/, its entry in <case>.pvd and a row
// of diagnostics.csv (and of shear.csv for simple shear), each file rewritten atomically; at the
// end, deposit_profile.csv. On several ranks a frame is a .pvtu in frames/ and one .vtu piece per
// rank in frames/<name>_NNNNNN/: every rank writes its piece (write_piece), then — once all pieces
// are there — rank 0 the pvtu, the pvd and the tables (write with `pieces` = the rank count).
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "case/case.hpp"
#include "diagnostics/diagnostics.hpp"
#include "io/checkpoint.hpp"
#include "io/hazard_maps.hpp"
#include "io/vtu_writer.hpp"

namespace gransph {

inline constexpr std::string_view diagnostics_header =
    "time,front_position,runout,max_speed,bulk_max_speed,kinetic_energy,max_height,stress_free_fraction,horizontal_travel,"
    "travel_angle\n";
inline constexpr std::string_view shear_header =
    "time,shear_strain,shear_stress,sigma_xx,sigma_yy,sigma_zz,I1,sqrt_J2,plastic_strain\n";

template <int Dim>
class FrameOutput {
 public:
  // `initial` are the case's initial particles: the front is measured from where they start.
  FrameOutput(const Case& c, const std::filesystem::path& dir, const Particles<Dim>& initial, const Kernel& W,
              const Material& material);
  // On several ranks, no rank holding every particle: the initial front is set from the bulk of
  // every rank's runs (bulk_runs, bulk_of below) before the first frame.
  FrameOutput(const Case& c, const std::filesystem::path& dir, const Kernel& W, const Material& material);
  void set_initial_front(const BulkExtent& bulk) { initial_front_ = bulk.end + 0.5 * dx_; }
  // On a DEM: the hazard maps from the initial particles (on several ranks every rank's share, with
  // the reductions over the ranks; the serial constructor calls it with all of them), and each
  // frame's sample of them on several ranks (every rank calls both).
  void start_hazard_maps(const Case& c, const Particles<Dim>& owned, const ProfileReduce& reduce);
  // (the travel from the release's crown on a DEM; nothing otherwise)
  std::optional<HazardMaps::Travel> sample_hazard_maps(const Particles<Dim>& owned, double time, const BulkExtent& bulk,
                                                       const ProfileReduce& reduce);

  // Continues the frames, the tables and the hazard maps of a checkpoint.
  void continue_from(const Checkpoint<Dim>& ck);
  // Rewrites the pvd and the tables with what they hold (after a restart: as of the checkpoint;
  // an interrupted run may have written more).
  void rewrite() const;
  // Writes the frame at `time` and its table rows; returns what was measured on it (on `p`, every
  // particle). With `pieces` > 0 the frame is the pvtu of that many pieces already written.
  FrameDiagnostics write(const Particles<Dim>& p, double time, int pieces = 0);
  // This rank's piece (its owned particles) of the next frame; advance() on the ranks that do not write().
  void write_piece(const Particles<Dim>& owned, double time, int rank);
  void advance() { ++frames_; }
  // The frame measured over ranks (write_frame in solver/run.cpp): a rank's runs of the bulk and
  // its partial given the bulk (diagnostics/diagnostics.hpp), then on rank 0 the figures of all
  // ranks' partials, and write_measured: the pvtu and the table row of them.
  std::vector<BulkRun> bulk_runs(const Particles<Dim>& owned) const;
  BulkExtent bulk_of(std::vector<BulkRun> runs) const;
  FramePartial partial(const Particles<Dim>& owned, const BulkExtent& bulk) const;
  FrameDiagnostics diagnostics(const FramePartial& all, const BulkExtent& bulk, double time) const;
  FrameDiagnostics write_measured(const FrameDiagnostics& d, int pieces);
  // At the end: deposit_profile.csv, or on a DEM the hazard maps (maps/*.tif). Under MPI every
  // rank calls it with its own material and the reductions over the ranks; rank 0 alone `write`s.
  void write_deposit_profile(const Particles<Dim>& p, const Kernel& W, const ProfileReduce& reduce = {},
                             bool write = true) const;
  // On a DEM, the hazard maps' figures for run.json (empty otherwise).
  std::map<std::string, double> hazard_summary() const { return hazard_ ? hazard_->summary() : std::map<std::string, double>{}; }
  // On a DEM, the hazard maps so far, for a checkpoint (empty otherwise); continue_from takes them back.
  std::string hazard_state() const { return hazard_ ? hazard_->state() : std::string(); }

  int frames() const { return frames_; }  // written so far (the next VTU's number)
  double seconds() const { return seconds_; }  // wall time spent writing frames
  const PvdFile& pvd() const { return pvd_; }
  const std::string& diagnostics_csv() const { return diagnostics_csv_; }
  const std::string& shear_csv() const { return shear_csv_; }

 private:
  std::filesystem::path dir_;
  std::string name_;
  double dx_, gap_;
  std::shared_ptr<const Bed> bed_;  // the case's (Case::bed)
  double shear_rate_;
  bool simple_shear_;
  void append_row(const FrameDiagnostics& d);
  void write_pvtu_of_pieces(double time, int pieces);  // the frame's pvtu over its pieces, listed in the pvd
  FrontGeometry front_geometry_;
  double initial_front_;
  StressFreeTest stress_free_;
  std::unique_ptr<HazardMaps> hazard_;  // on a DEM (3D): sampled at every frame
  PvdFile pvd_;
  std::string diagnostics_csv_{diagnostics_header}, shear_csv_{shear_header};
  int frames_ = 0;
  double seconds_ = 0;
};

}  // namespace gransph
