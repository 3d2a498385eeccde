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

template <int Dim>
void tally_density(TimeStepRecord& t, const Particles<Dim>& p, double rho0) {
  for (std::size_t a = 0; a < p.n_material; ++a) {
    t.density_ratio_min = std::min(t.density_ratio_min, p.rho[a] / rho0);
    t.density_ratio_max = std::max(t.density_ratio_max, p.rho[a] / rho0);
  }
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

// Runs `f` on every rank; under MPI an error of any rank is thrown on all (AllRanksError).
template <class F>
void on_all_ranks(const Communicator& comm, F&& f) {
  std::string error;
  try {
    f();
  } catch (const Error& e) {
    if (!comm.parallel()) throw;
    error = e.what();
  }
  if (comm.parallel() && !(error = comm.first_error(error)).empty()) throw AllRanksError(error);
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

// Every rank's checkpoint piece, in rank order, on rank 0 (empty elsewhere).
std::vector<CheckpointPiece> gather_pieces(const Communicator& comm, const CheckpointPiece& mine) {
  Communicator::Bytes b(mine.file.begin(), mine.file.end());
  b.push_back('\0');
  for (const std::uint64_t v : {mine.length, mine.checksum}) {
    const char* at = reinterpret_cast<const char*>(&v);
    b.insert(b.end(), at, at + sizeof v);
  }
  const Communicator::Bytes all = comm.gather(b);
  std::vector<CheckpointPiece> pieces;
  for (const char* r = all.data(); r < all.data() + all.size();) {
    CheckpointPiece p;
    p.file = r;
    r += p.file.size() + 1;
    std::memcpy(&p.length, r, sizeof p.length);
    std::memcpy(&p.checksum, r + sizeof p.length, sizeof p.checksum);
    r += 2 * sizeof(std::uint64_t);
    pieces.push_back(p);
  }
  return pieces;
}

// A frame on several ranks, no particle gathered: every rank writes its piece and measures its own
// particles (its runs of the bulk, then its partial sums given the bulk, diagnostics/diagnostics.hpp);
// rank 0 combines them and writes the pvtu and the table row. The figures are those of the serial
// run to the bit (runs merged exactly, maxima and counts exact, the kinetic energy in fixed point).
// Returns the bulk's largest speed (every rank).
// The bulk of every rank's particles: each rank's runs along the bed gathered on rank 0, merged
// there, the extent sent back (~24 bytes a run; no particle gathered).
template <int Dim>
BulkExtent bulk_over_ranks(const Communicator& comm, const FrameOutput<Dim>& output, const Particles<Dim>& owned) {
  return bulk_of_ranks(comm, output.bulk_runs(owned), [&](std::vector<BulkRun> all) { return output.bulk_of(std::move(all)); });
}

template <int Dim>
double write_frame_over_ranks(const Communicator& comm, const Solver<Dim>& solver, FrameOutput<Dim>& output,
                              TimeStepRecord& time_step, bool tally, double rho0) {
  const Particles<Dim> owned = solver.slabs()->owned(solver.particles());
  on_all_ranks(comm, [&] { output.write_piece(owned, solver.time(), comm.rank()); });
  const BulkExtent bulk = bulk_over_ranks(comm, output, owned);
  FramePartial part = output.partial(owned, bulk);
  double maxima[5] = {part.max_speed2, part.bulk_max_speed2, part.max_height, 0.0, 0.0};
  TimeStepRecord mine_rho;  // this rank's ρ/ρ₀ range
  tally_density(mine_rho, owned, rho0);
  maxima[3] = -mine_rho.density_ratio_min, maxima[4] = mine_rho.density_ratio_max;
  comm.max(maxima, 5);
  long counts[2] = {part.flowing, part.flowing_stress_free};
  comm.sum(counts, 2);
  const char* ke = reinterpret_cast<const char*>(&part.kinetic_energy);
  const Communicator::Bytes energies = comm.gather(Communicator::Bytes(ke, ke + sizeof part.kinetic_energy));
  double bulk_max_speed = 0.0;
  on_all_ranks(comm, [&] {
    if (comm.rank() != 0) return output.advance();
    FramePartial all{0, maxima[0], maxima[1], maxima[2], counts[0], counts[1]};
    for (std::size_t r = 0; r < energies.size() / sizeof(FixedPointSum); ++r) {
      FixedPointSum e;
      std::memcpy(&e, energies.data() + r * sizeof e, sizeof e);
      all.kinetic_energy += e;
    }
    if (tally) {
      time_step.density_ratio_min = std::min(time_step.density_ratio_min, -maxima[3]);
      time_step.density_ratio_max = std::max(time_step.density_ratio_max, maxima[4]);
    }
    bulk_max_speed = output.write_measured(output.diagnostics(all, bulk, solver.time()), comm.size()).bulk_max_speed;
  });
  comm.broadcast(bulk_max_speed);
  return bulk_max_speed;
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

// Under MPI (more than one rank) every rank runs this loop, writes its pieces of the frames and
// checkpoints and measures its own particles for the diagnostics (write_frame_over_ranks); rank 0
// alone writes the other files and shares what decides the loop (the bulk's speed for the at-rest
// test, a signal, an error). No rank holds every particle: at the end the deposit profile is
// reduced over the ranks from each one's material (profile_reduce).
template <int Dim>
RunResult run(const Case& c, const RunOptions& options) {
  const Communicator& comm = Communicator::world();
  const bool root = comm.rank() == 0;
  RunResult result;
  result.out_dir = options.out_dir.empty() ? fs::path("output") / c.name : options.out_dir;
  const fs::path dir = result.out_dir;
  std::optional<RestartPoint<Dim>> restart = open_output<Dim>(c, options, dir, comm);
  // As the run starts, before the solver is built, so that a failed or interrupted run has it too;
  // a restart keeps it as it is (the user may have edited it). Rank 0 alone writes files.
  on_all_ranks(comm, [&] {
    if (root && (!restart || !fs::exists(paraview_script_path(dir, c.name)))) write_paraview_script(c, dir);
  });
  const WallClock wall(restart ? restart->ck.wall_seconds : 0.0);

  Solver<Dim> solver(c);
  // Serially the initial particles give the initial front; on several ranks (none holds them all)
  // the bulk of the ranks' runs.
  std::optional<FrameOutput<Dim>> frames;
  if (const Slabs<Dim>* slabs = solver.slabs()) {
    const Particles<Dim> owned = slabs->owned(solver.particles());
    long counts[2] = {static_cast<long>(owned.n_material), static_cast<long>(owned.n_boundary())};
    comm.sum(counts, 2);
    result.material_particles = static_cast<std::size_t>(counts[0]);
    result.boundary_particles = static_cast<std::size_t>(counts[1]);
    frames.emplace(c, dir, solver.kernel(), solver.material());
    frames->set_initial_front(bulk_over_ranks(comm, *frames, owned));
  } else {
    const Particles<Dim>& initial = solver.all_particles();
    result.material_particles = initial.n_material;
    result.boundary_particles = initial.n_boundary();
    frames.emplace(c, dir, initial, solver.kernel(), solver.material());
  }
  FrameOutput<Dim>& output = *frames;
  const int restarts = restart ? continue_from(*restart, solver, output, result) : 0;
  Kept kept;
  if (restart) {
    if (!restart->ck.pvd_frames.empty())
      kept.frame = restart->ck.pvd_frames.back().second, kept.frame_time = restart->ck.pvd_frames.back().first;
    kept.checkpoint = result.checkpoint, kept.checkpoint_time = result.checkpoint_time;
  }
  // The signal handlers' note follows it (solver/interrupts.hpp).
  auto publish = [&] { Interrupts::set_kept_note(kept.note(dir)); };
  Schedule schedule(schedule_settings(c), solver.time(), restart ? restart->ck.next_frame : 1,
                    restart ? restart->ck.rest_since : -1.0);
  CheckpointSlots slots(dir, restart ? 1 - restart->slot : 0);
  const std::uint64_t hash = case_hash(c);

  // Rank 0 writes run.json; a failure of it stops every rank (AllRanksError), as any other file's.
  auto record = [&](const std::string& status) {
    on_all_ranks(comm, [&] {
      if (root) write_run_record(dir, c, record_of(status, result, solver, output, restarts, options.command_line));
    });
  };
  // Serially one file; on several ranks each rank's piece, then (all pieces written) rank 0's manifest.
  auto checkpoint = [&](bool finished) {
    std::vector<CheckpointPiece> pieces;
    if (comm.parallel()) {
      std::vector<std::uint64_t> keys;
      const Particles<Dim> mine = solver.slabs()->owned(solver.particles(), &keys);
      CheckpointPiece piece;
      on_all_ranks(comm, [&] { piece = slots.write_piece(mine, keys, hash, solver.steps(), comm.rank()); });
      pieces = gather_pieces(comm, piece);
    }
    Checkpoint<Dim> ck = checkpoint_of(solver, comm.parallel() ? Particles<Dim>{} : solver.all_particles(), schedule, output);
    ck.case_hash = hash, ck.wall_seconds = wall(), ck.restarts = restarts;
    ck.finished = finished, ck.stop_reason = result.stop_reason;
    on_all_ranks(comm, [&] {
      if (!comm.parallel()) result.checkpoint = slots.write(ck);
      else result.checkpoint = root ? slots.write_manifest(ck, pieces) : slots.skip();
    });
    result.checkpoint_time = ck.time;
    kept.checkpoint = result.checkpoint, kept.checkpoint_time = ck.time;
    publish();
  };
  auto finish = [&](const std::string& status) {
    summarise(result, status, solver, output, wall());
    if (comm.parallel()) {
      result.rank_communication_seconds = comm.each(comm.seconds());
      result.rank_phase_seconds = comm.each(solver.timers().total());
      result.rank_peak_rss_bytes = comm.each(peak_rss_bytes());
      const auto& ghost = solver.slabs()->ghost();
      const auto ghosts = static_cast<double>(std::count(ghost.begin(), ghost.end(), std::uint8_t{1}));
      result.rank_ghosts = comm.each(ghosts);
      result.rank_bytes_sent = comm.each(comm.bytes_sent());
      result.rank_particles = comm.each(static_cast<double>(ghost.size()) - ghosts);
    }
    const Particles<Dim>& mine = solver.final_material_positions_and_volumes();
    ProfileReduce reduce;
    if (comm.parallel()) reduce = profile_reduce(comm);
    on_all_ranks(comm, [&] { output.write_deposit_profile(mine, solver.kernel(), reduce, root); });
    record(status);
  };
  // A frame: serially one VTU; on several ranks write_frame_over_ranks (the simple shear's block
  // averages still from the particles gathered on rank 0). Returns the bulk's largest speed (every rank).
  auto frame_written = [&] {
    kept.frame = fmt::format("frames/{}_{:06d}.{}", c.name, output.frames() - 1, comm.parallel() ? "pvtu" : "vtu");
    kept.frame_time = solver.time();
    publish();
  };
  auto write_frame = [&](bool tally) {
    if (comm.parallel() && c.setup_kind != Setup::simple_shear) {
      const double bulk_max_speed = write_frame_over_ranks(comm, solver, output, result.time_step, tally, c.density);
      frame_written();
      return bulk_max_speed;
    }
    const Particles<Dim>& all = solver.all_particles();
    if (comm.parallel())
      on_all_ranks(comm, [&] { output.write_piece(solver.slabs()->owned(solver.particles()), solver.time(), comm.rank()); });
    double bulk_max_speed = 0.0;
    on_all_ranks(comm, [&] {
      if (!root) return output.advance();
      if (tally) tally_density(result.time_step, all, c.density);
      bulk_max_speed = output.write(all, solver.time(), comm.parallel() ? comm.size() : 0).bulk_max_speed;
    });
    comm.broadcast(bulk_max_speed);
    frame_written();
    return bulk_max_speed;
  };
  auto progress = [&](bool finished) {
    if (root && options.on_progress) options.on_progress({solver.time(), c.end_time, wall(), solver.steps(), finished});
  };

  const Interrupts interrupts(options.handle_signals, options.interrupt_after_steps, root);
  publish();
  try {
    record("running");
    if (restart) {
      if (root) output.rewrite();
    } else {
      write_frame(false);
      checkpoint(false);  // a good state to come back to, whatever happens next
    }
    StepLimits limits = solver.step_limits();
    while (true) {
      const double dt = schedule.step(solver.time(), limits.dt());
      if (schedule.collapsed(dt)) throw step_collapsed(solver, dt);
      tally(result.time_step, limits, dt);
      const WallClock step_clock(0.0);
      solver.step(dt);
      // The step's one reduction over the ranks: the next limits, a signal, an error of any rank.
      const Agreed agreed = solver.agree(interrupts.requested(solver.steps()));
      limits = agreed.limits;
      result.step_seconds += step_clock();
      progress(false);
      if (schedule.output_due(solver.time())) {
        const double bulk_max_speed = write_frame(true);
        const Schedule::Stop stop = schedule.frame_written(solver.time(), bulk_max_speed);
        if (stop != Schedule::Stop::none) {
          result.stop_reason = to_string(stop);
          break;
        }
      }
      if (const int sig = agreed.signal) {
        checkpoint(false);
        progress(true);
        result.signal = sig;
        result.stop_reason = signal_name(sig);
        finish("interrupted");
        return result;
      }
      if (schedule.checkpoint_due(solver.time())) {
        checkpoint(false);
        schedule.checkpoint_written(solver.time());
      }
    }
    checkpoint(true);
    progress(true);
    finish("completed");
  } catch (const SimulationError& e) {
    // Raised on every rank together (Solver::agree). The failed state is not checkpointed: the
    // newest checkpoint is the last good state.
    progress(true);
    result.stop_reason = e.what();
    write_after_failure([&] { finish(std::string("failed: ") + e.what()); }, options.on_warning);
    throw SimulationError(kept.after(e.what(), dir));
  } catch (const AllRanksError& e) {
    // An output failure every rank met together (disk full, folder gone, a file one rank cannot
    // write): say so in run.json if that can still be written, then name what is kept.
    progress(true);
    result.stop_reason = e.what();
    write_after_failure([&] { record(std::string("failed: ") + e.what()); }, {});
    throw AllRanksError(kept.after(e.what(), dir));
  } catch (const Error& e) {
    // Serially as above. Under MPI an error of this rank alone (no collective call may follow: the
    // other ranks wait for this one elsewhere): it names what is kept, and the caller stops all ranks.
    progress(true);
    result.stop_reason = e.what();
    if (!comm.parallel()) write_after_failure([&] { record(std::string("failed: ") + e.what()); }, {});
    if (kept.note(dir).empty()) throw;
    throw Error(kept.after(e.what(), dir));
  }
  return result;
}

}  // namespace

RunResult run_case(const Case& c, const RunOptions& options) {
  return c.dimension == 3 ? run<3>(c, options) : run<2>(c, options);
}

}  // namespace gransph
