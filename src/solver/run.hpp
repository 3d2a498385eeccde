#pragma once
// A whole run: the time loop with its output schedule and stop conditions, writing
// output/<case>/ — <name>.pvd, frames/<name>_NNNNNN.vtu, diagnostics.csv, deposit_profile.csv
// (shear.csv for simple shear), run.json and checkpoint_A.bin / checkpoint_B.bin (the newest two
// checkpoints, every case.checkpoint_interval of simulated time, at the end and on SIGINT/SIGTERM).
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "case/case.hpp"
#include "io/run_record.hpp"  // git_revision()

namespace gransph {

// Where a run stands, for a progress display (the library itself never prints).
struct RunProgress {
  double time, end_time, wall_seconds;
  long steps;
  bool finished;  // the last call of the run
};

// The library neither prints nor sets the thread count (the caller does: omp_set_num_threads).
struct RunOptions {
  std::filesystem::path out_dir;  // empty: output/<case name>
  bool overwrite = false;  // replace the output of an earlier run in out_dir
  std::string command_line;
  // Called after every step (and once at the end with finished = true); may be empty.
  std::function<void(const RunProgress&)> on_progress;
  // Called with a warning the user should see (e.g. a damaged checkpoint skipped); may be empty.
  std::function<void(const std::string&)> on_warning;
  // Continue the run in out_dir from its newest valid checkpoint (same case; end_time may be later,
  // the cfl factors different).
  bool restart = false;
  // SIGINT/SIGTERM: finish the step, write the frames due and a checkpoint, return with
  // status "interrupted" (a second signal exits at once). Installed for the run only.
  bool handle_signals = false;
  // For tests: behave as if SIGINT arrived once the solver has made this many steps (0: never).
  long interrupt_after_steps = 0;
};

struct RunResult {
  std::filesystem::path out_dir;
  std::string status;       // "completed", "interrupted", or "failed: ..."
  std::string stop_reason;  // "end_time", "at_rest", "SIGINT"/"SIGTERM", or the error
  long steps = 0;
  double simulated_time = 0, wall_seconds = 0, particle_steps_per_second = 0;
  // Wall seconds of the steps alone (this process; setup, frames and checkpoints not counted): the
  // stepping rate is material particles × steps / step_seconds.
  double step_seconds = 0;
  // Under MPI, per rank (gathered as the run ends): seconds in the phases of the step, and in
  // collective calls (waits included). Empty on one rank.
  std::vector<double> rank_phase_seconds, rank_communication_seconds;
  // Under MPI, per rank: the peak resident set [bytes] as the time loop ends (before the deposit
  // profile gathers the particles on rank 0). Empty on one rank.
  std::vector<double> rank_peak_rss_bytes;
  std::vector<double> rank_particles, rank_ghosts;  // under MPI, per rank as the run ends: owned, ghosts
  std::vector<double> rank_bytes_sent;  // under MPI, per rank: Communicator::bytes_sent
  std::size_t material_particles = 0, boundary_particles = 0;
  int frames = 0;
  int signal = 0;                    // the signal that interrupted the run (0: none)
  std::filesystem::path checkpoint;  // the newest checkpoint written (or kept)
  double checkpoint_time = -1;
  double restarted_from = -1;        // simulated time of the checkpoint continued from (-1: fresh run)
  TimeStepRecord time_step;          // which bound set the steps (run.json "time_step")
};

// Runs the case; a simulation failure is reported in the result (status) after everything
// computed so far is written, then rethrown as SimulationError (naming the frame and checkpoint
// kept). An interruption returns normally with status "interrupted" and `signal` set.
RunResult run_case(const Case& c, const RunOptions& options);

// git_revision(): io/run_record.hpp

}  // namespace gransph
