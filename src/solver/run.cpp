#include "solver/run.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <functional>
#include <optional>

#include <sys/resource.h>

#include <fmt/format.h>

#include "core/error.hpp"
#include "io/frame_output.hpp"
#include "io/output_folder.hpp"
#include "io/paraview_script.hpp"
#include "io/run_record.hpp"
#include "parallel/communicator.hpp"
#include "parallel/reductions.hpp"
#include "solver/interrupts.hpp"
#include "solver/restart.hpp"
#include "solver/run_over_ranks.hpp"
#include "solver/schedule.hpp"
#include "solver/solver.hpp"

namespace gransph {

namespace fs = std::filesystem;

namespace {

// The time step collapsed: name the particle that drives it down, the largest acceleration (or speed).
template <int Dim>
SimulationError step_collapsed(const Solver<Dim>& solver, double dt) {
  const Particles<Dim>& p = solver.particles();
  std::size_t worst = 0;
  double amax = -1, umax = 0;
  for (std::size_t a = 0; a < p.n_material; ++a) {
    const double an = p.a[a].norm();
    if (!(an <= amax)) amax = an, worst = a;  // NaN wins
    umax = std::max(umax, p.u[a].norm());
  }
  return SimulationError(fmt::format(
      "at t = {:.6g} s (step {}): the time step collapsed to {:.3g} s; particle {} has acceleration "
      "|a| = {:.3g} m/s^2 (largest speed {:.3g} m/s); likely cause: the run became unstable — lower "
      "numerics.cfl / numerics.cfl_force or refine numerics.particle_spacing",
      solver.time(), solver.steps() + 1, dt, p.n_material ? p.id[worst] : -1, amax, umax));
}

// Which bound set this step (docs/method.md §4), for run.json.
void tally(TimeStepRecord& t, const StepLimits& l, double dt) {
  if (dt < l.dt()) ++t.frame_time;
  else if (l.acoustic <= std::min(l.viscous, l.force)) ++t.acoustic;
  else if (l.viscous <= l.force) ++t.viscous;
  else ++t.force;
  t.smallest_acoustic = std::min(t.smallest_acoustic, l.acoustic);
  t.smallest_viscous = std::min(t.smallest_viscous, l.viscous);
  t.smallest_force = std::min(t.smallest_force, l.force);
  t.dt_min = std::min(t.dt_min, dt), t.dt_max = std::max(t.dt_max, dt);
}


// What a run has left to look at so far: its last good frame (the file, relative to the output
// folder, as the pvd lists it) and its newest checkpoint. Every rank keeps it (each knows what the
// collective writes achieved), so whichever rank fails, or rank 0 when a signal arrives, names them.
struct Kept {
  std::string frame;
  double frame_time = 0;
  fs::path checkpoint;
  double checkpoint_time = 0;
  // "kept: the last good frame F (t = …) and the checkpoint C (t = …)" ("" when nothing is yet).
  std::string note(const fs::path& dir) const {
    if (frame.empty() && checkpoint.empty()) return "";
    std::string kept = "kept: ";
    if (!frame.empty()) kept += fmt::format("the last good frame {} (t = {:.6g} s)", frame, frame_time);
    if (!checkpoint.empty())
      kept += fmt::format("{}the checkpoint {} (t = {:.6g} s)", frame.empty() ? "" : " and ",
                          (dir / checkpoint.filename()).string(), checkpoint_time);
    return kept;
  }
  // `message`, then "; " and the note if there is one.
  std::string after(const std::string& message, const fs::path& dir) const {
    const std::string n = note(dir);
    return n.empty() ? message : message + "; " + n;
  }
};

template <int Dim>
Checkpoint<Dim> checkpoint_of(const Solver<Dim>& solver, const Particles<Dim>& all, const Schedule& schedule,
                              const FrameOutput<Dim>& output) {
  Checkpoint<Dim> ck;
  const SolverState st = solver.state();
  ck.time = st.time, ck.last_dt = st.last_dt, ck.steps = st.steps;
  ck.next_frame = schedule.next_frame();
  ck.rest_since = schedule.rest_since();
  ck.frames = output.frames();
  ck.pvd_frames = output.pvd().frames();
  ck.diagnostics_csv = output.diagnostics_csv();
  ck.shear_csv = output.shear_csv();
  ck.hazard_maps = output.hazard_state();
  ck.particles = all;
  return ck;
}

// The record so far (`result`) with what the solver and the output know: run.json's contents.
template <int Dim>
RunRecord record_of(const std::string& status, const RunResult& result, const Solver<Dim>& solver,
                    const FrameOutput<Dim>& output, int restarts, const std::string& command_line) {
  RunRecord r = result;
  r.status = status;
  r.steps = solver.steps(), r.simulated_time = solver.time();
  r.frames = output.frames();
  r.p_wave_speed = solver.p_wave_speed(), r.smoothing_length = solver.kernel().h();
  const PhaseTimes& t = solver.timers();
  r.phase_seconds = {{"neighbours", t.neighbours}, {"boundary", t.boundary},       {"stress", t.stress},
                     {"forces", t.forces},         {"integration", t.integration}, {"output", output.seconds()}};
  r.restarts = restarts;
  r.command_line = command_line;
  if (const Slabs<Dim>* slabs = solver.slabs())
    r.ranks = slabs->comm().size(), r.rebalances = slabs->rebalances();
  r.hazard_maps = output.hazard_summary();
  return r;
}


// The output folder made ready (by rank 0); on a restart, the newest valid checkpoint in it (read
// by every rank, before rank 0 removes the frames after it).
template <int Dim>
std::optional<RestartPoint<Dim>> open_output(const Case& c, const RunOptions& options, const fs::path& dir,
                                             const Communicator& comm) {
  const bool root = comm.rank() == 0;
  std::optional<RestartPoint<Dim>> r;
  if (options.restart)
    on_all_ranks(comm, [&] { r = load_restart_point<Dim>(dir, c, root ? options.on_warning : nullptr, comm); });
  on_all_ranks(comm, [&] {
    if (!root) return;
    if (r) reopen_output_folder(dir, c.name, r->ck.frames);
    else prepare_output_folder(dir, c.name, options.overwrite);
  });
  return r;
}



// This process's peak resident set so far [bytes].
double peak_rss_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return 1024.0 * static_cast<double>(u.ru_maxrss);
}

// Wall time of the run, over all its restarts.
class WallClock {
 public:
  explicit WallClock(double before) : before_(before), start_(std::chrono::steady_clock::now()) {}
  double operator()() const {
    return before_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  double before_;
  std::chrono::steady_clock::time_point start_;
};

// Continues the solver and the frames from the checkpoint; returns the run's restart count.
template <int Dim>
int continue_from(RestartPoint<Dim>& r, Solver<Dim>& solver, FrameOutput<Dim>& output, RunResult& result) {
  Checkpoint<Dim>& ck = r.ck;
  solver.restore({ck.time, ck.last_dt, ck.steps}, std::move(ck.particles), std::move(r.keys));
  output.continue_from(ck);
  result.restarted_from = result.checkpoint_time = ck.time;
  result.checkpoint = r.file;
  return ck.restarts + 1;
}

template <int Dim>
void summarise(RunResult& result, const std::string& status, const Solver<Dim>& solver,
               const FrameOutput<Dim>& output, double wall_seconds) {
  result.status = status;
  result.steps = solver.steps();
  result.simulated_time = solver.time();
  result.frames = output.frames();
  result.wall_seconds = wall_seconds;
  result.particle_steps_per_second =
      wall_seconds > 0 ? static_cast<double>(result.material_particles) * solver.steps() / wall_seconds : 0.0;
}

// Writes what it can after a failure; a failure of that is passed to `warn` (if any), not thrown.
template <class Write>
void write_after_failure(Write&& write, const std::function<void(const std::string&)>& warn) {
  try {
    write();
  } catch (const Error& e) {
    if (warn) warn(e.what());
  }
}

// The time loop and what it shares with its checkpoints, frames and stops. Under MPI (more than
// one rank) every rank runs it, writes its pieces of the frames and checkpoints and measures its own
// particles for the diagnostics (write_frame_over_ranks); rank 0 alone writes the other files and
// shares what decides the loop (the bulk's speed for the at-rest test, a signal, an error). No rank
// holds every particle: at the end the deposit profile is reduced over the ranks from each one's
// material (profile_reduce).
template <int Dim>
class RunLoop {
 public:
  RunLoop(const Case& c, const RunOptions& options, const Communicator& comm, Solver<Dim>& solver,
          std::optional<RestartPoint<Dim>>& restart, RunResult& result, const WallClock& wall)
      : c_(c), options_(options), comm_(comm), root_(comm.rank() == 0), solver_(solver), result_(result),
        dir_(result.out_dir), wall_(wall),
        schedule_(schedule_settings(c), restart ? restart->ck.time : solver.time(), restart ? restart->ck.next_frame : 1,
                  restart ? restart->ck.rest_since : -1.0),
        slots_(dir_, restart ? 1 - restart->slot : 0), hash_(case_hash(c)) {
    open_frames();
    if (!restart) return;
    restarts_ = continue_from(*restart, solver_, output(), result_);
    if (!restart->ck.pvd_frames.empty())
      kept_.frame = restart->ck.pvd_frames.back().second, kept_.frame_time = restart->ck.pvd_frames.back().first;
    kept_.checkpoint = result_.checkpoint, kept_.checkpoint_time = result_.checkpoint_time;
  }

  // The run to its end, or to a signal; a failure is recorded, then rethrown naming what is kept.
  void run() {
    const Interrupts interrupts(options_.handle_signals, options_.interrupt_after_steps, root_);
    publish();
    try {
      steps(interrupts);
    } catch (const SimulationError& e) {
      // Raised on every rank together (Solver::agree). The failed state is not checkpointed: the
      // newest checkpoint is the last good state.
      failed(e.what(), [&] { finish(std::string("failed: ") + e.what()); }, options_.on_warning);
      throw SimulationError(kept_.after(e.what(), dir_));
    } catch (const AllRanksError& e) {
      // An output failure every rank met together (disk full, folder gone, a file one rank cannot
      // write): say so in run.json if that can still be written, then name what is kept.
      failed(e.what(), [&] { record(std::string("failed: ") + e.what()); }, {});
      throw AllRanksError(kept_.after(e.what(), dir_));
    } catch (const Error& e) {
      // Serially as above. Under MPI an error of this rank alone (no collective call may follow: the
      // other ranks wait for this one elsewhere): it names what is kept, and the caller stops all ranks.
      failed(e.what(), [&] { if (!comm_.parallel()) record(std::string("failed: ") + e.what()); }, {});
      if (kept_.note(dir_).empty()) throw;
      throw Error(kept_.after(e.what(), dir_));
    }
  }

 private:
  FrameOutput<Dim>& output() { return *frames_; }

  // Serially the initial particles give the initial front; on several ranks (none holds them all)
  // the bulk of the ranks' runs.
  void open_frames() {
    if (const Slabs<Dim>* slabs = solver_.slabs()) {
      const Particles<Dim> owned = slabs->owned(solver_.particles());
      enum class Count { material, boundary, count };
      Named<Count, long> counts;
      counts[Count::material] = static_cast<long>(owned.n_material);
      counts[Count::boundary] = static_cast<long>(owned.n_boundary());
      comm_.sum(counts);
      result_.material_particles = static_cast<std::size_t>(counts[Count::material]);
      result_.boundary_particles = static_cast<std::size_t>(counts[Count::boundary]);
      frames_.emplace(c_, dir_, solver_.kernel(), solver_.material());
      frames_->set_initial_front(bulk_over_ranks(comm_, *frames_, owned));
      frames_->start_hazard_maps(c_, owned, profile_reduce(comm_));
    } else {
      const Particles<Dim>& initial = solver_.all_particles();
      result_.material_particles = initial.n_material;
      result_.boundary_particles = initial.n_boundary();
      frames_.emplace(c_, dir_, initial, solver_.kernel(), solver_.material());
    }
  }

  void steps(const Interrupts& interrupts) {
    record("running");
    if (restarts_ > 0) {  // restarted (continue_from counts this one)
      if (root_) output().rewrite();
    } else {
      write_frame(false);
      checkpoint(false);  // a good state to come back to, whatever happens next
    }
    StepLimits limits = solver_.step_limits();
    while (true) {
      const double dt = schedule_.step(solver_.time(), limits.dt());
      if (schedule_.collapsed(dt)) throw step_collapsed(solver_, dt);
      tally(result_.time_step, limits, dt);
      const WallClock step_clock(0.0);
      solver_.step(dt);
      // The step's one reduction over the ranks: the next limits, a signal, an error of any rank.
      const Agreed agreed = solver_.agree(interrupts.requested(solver_.steps()));
      limits = agreed.limits;
      result_.step_seconds += step_clock();
      progress(false);
      if (schedule_.output_due(solver_.time())) {
        const Schedule::Stop stop = schedule_.frame_written(solver_.time(), write_frame(true));
        if (stop != Schedule::Stop::none) {
          result_.stop_reason = to_string(stop);
          break;
        }
      }
      if (const int sig = agreed.signal) {
        checkpoint(false);
        progress(true);
        result_.signal = sig;
        result_.stop_reason = signal_name(sig);
        return finish("interrupted");
      }
      if (schedule_.checkpoint_due(solver_.time())) {
        checkpoint(false);
        schedule_.checkpoint_written(solver_.time());
      }
    }
    checkpoint(true);
    progress(true);
    finish("completed");
  }

  // The signal handlers' note follows what is kept (solver/interrupts.hpp).
  void publish() const { Interrupts::set_kept_note(kept_.note(dir_)); }

  void progress(bool finished) const {
    if (root_ && options_.on_progress)
      options_.on_progress({solver_.time(), c_.end_time, wall_(), solver_.steps(), finished});
  }

  // Rank 0 writes run.json; a failure of it stops every rank (AllRanksError), as any other file's.
  void record(const std::string& status) {
    on_all_ranks(comm_, [&] {
      if (root_) write_run_record(dir_, c_, record_of(status, result_, solver_, output(), restarts_, options_.command_line));
    });
  }

  // Serially one file; on several ranks each rank's piece, then (all pieces written) rank 0's manifest.
  void checkpoint(bool finished) {
    std::vector<CheckpointPiece> pieces;
    if (comm_.parallel()) {
      std::vector<std::uint64_t> keys;
      const Particles<Dim> mine = solver_.slabs()->owned(solver_.particles(), &keys);
      CheckpointPiece piece;
      on_all_ranks(comm_, [&] { piece = slots_.write_piece(mine, keys, hash_, solver_.steps(), comm_.rank()); });
      pieces = gather_pieces(comm_, piece);
    }
    Checkpoint<Dim> ck = checkpoint_of(solver_, comm_.parallel() ? Particles<Dim>{} : solver_.all_particles(), schedule_, output());
    ck.case_hash = hash_, ck.wall_seconds = wall_(), ck.restarts = restarts_;
    ck.finished = finished, ck.stop_reason = result_.stop_reason;
    on_all_ranks(comm_, [&] {
      if (!comm_.parallel()) result_.checkpoint = slots_.write(ck);
      else result_.checkpoint = root_ ? slots_.write_manifest(ck, pieces) : slots_.skip();
    });
    result_.checkpoint_time = ck.time;
    kept_.checkpoint = result_.checkpoint, kept_.checkpoint_time = ck.time;
    publish();
  }

  // A frame: serially one VTU; on several ranks write_frame_over_ranks (the simple shear's block
  // averages still from the particles gathered on rank 0). Returns the bulk's largest speed (every rank).
  double write_frame(bool tally) {
    double bulk_max_speed = 0.0;
    if (comm_.parallel() && c_.setup_kind != Setup::simple_shear) {
      bulk_max_speed = write_frame_over_ranks(comm_, solver_, output(), result_.time_step, tally, c_.density);
    } else {
      const Particles<Dim>& all = solver_.all_particles();
      if (comm_.parallel())
        on_all_ranks(comm_, [&] { output().write_piece(solver_.slabs()->owned(solver_.particles()), solver_.time(), comm_.rank()); });
      on_all_ranks(comm_, [&] {
        if (!root_) return output().advance();
        if (tally) tally_density(result_.time_step, all, c_.density);
        bulk_max_speed = output().write(all, solver_.time(), comm_.parallel() ? comm_.size() : 0).bulk_max_speed;
      });
      comm_.broadcast(bulk_max_speed);
    }
    kept_.frame = fmt::format("frames/{}_{:06d}.{}", c_.name, output().frames() - 1, comm_.parallel() ? "pvtu" : "vtu");
    kept_.frame_time = solver_.time();
    publish();
    return bulk_max_speed;
  }

  // The deposit profile and run.json, with the ranks' shares of the work under MPI.
  void finish(const std::string& status) {
    summarise(result_, status, solver_, output(), wall_());
    if (comm_.parallel()) {
      result_.rank_communication_seconds = comm_.each(comm_.seconds());
      result_.rank_phase_seconds = comm_.each(solver_.timers().total());
      result_.rank_peak_rss_bytes = comm_.each(peak_rss_bytes());
      const auto& ghost = solver_.slabs()->ghost();
      const auto ghosts = static_cast<double>(std::count(ghost.begin(), ghost.end(), std::uint8_t{1}));
      result_.rank_ghosts = comm_.each(ghosts);
      result_.rank_bytes_sent = comm_.each(comm_.bytes_sent());
      result_.rank_particles = comm_.each(static_cast<double>(ghost.size()) - ghosts);
    }
    const Particles<Dim>& mine = solver_.final_material_positions_and_volumes();
    ProfileReduce reduce;
    if (comm_.parallel()) reduce = profile_reduce(comm_);
    on_all_ranks(comm_, [&] { output().write_deposit_profile(mine, solver_.kernel(), reduce, root_); });
    record(status);
  }

  // After a failure: the last progress call, the reason, and what can still be written.
  template <class Write>
  void failed(const std::string& reason, Write&& write, const std::function<void(const std::string&)>& warn) {
    progress(true);
    result_.stop_reason = reason;
    write_after_failure(std::forward<Write>(write), warn);
  }

  const Case& c_;
  const RunOptions& options_;
  const Communicator& comm_;
  const bool root_;
  Solver<Dim>& solver_;
  RunResult& result_;
  const fs::path dir_;
  const WallClock wall_;
  std::optional<FrameOutput<Dim>> frames_;
  Schedule schedule_;
  CheckpointSlots slots_;
  const std::uint64_t hash_;
  int restarts_ = 0;  // this run's restarts so far, this one included (0: a fresh run)
  Kept kept_;
};

template <int Dim>
RunResult run(const Case& c, const RunOptions& options) {
  const Communicator& comm = Communicator::world();
  RunResult result;
  result.out_dir = options.out_dir.empty() ? fs::path("output") / c.name : options.out_dir;
  const fs::path& dir = result.out_dir;
  std::optional<RestartPoint<Dim>> restart = open_output<Dim>(c, options, dir, comm);
  // As the run starts, before the solver is built, so that a failed or interrupted run has it too;
  // a restart keeps it as it is (the user may have edited it). Rank 0 alone writes files.
  on_all_ranks(comm, [&] {
    if (comm.rank() == 0 && (!restart || !fs::exists(paraview_script_path(dir, c.name)))) write_paraview_script(c, dir);
  });
  const WallClock wall(restart ? restart->ck.wall_seconds : 0.0);
  Solver<Dim> solver(c);
  RunLoop<Dim>(c, options, comm, solver, restart, result, wall).run();
  return result;
}

}  // namespace

RunResult run_case(const Case& c, const RunOptions& options) {
  return c.dimension == 3 ? run<3>(c, options) : run<2>(c, options);
}

}  // namespace gransph
