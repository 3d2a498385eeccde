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
#include "io/run_record.hpp"  // RunRecord, git_revision()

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

// The run's record (run.json, io/run_record.hpp), where it was written and what stopped it.
struct RunResult : RunRecord {
  std::filesystem::path out_dir;
  int signal = 0;  // the signal that interrupted the run (0: none)
};

// Runs the case; a simulation failure is reported in the result (status) after everything
// computed so far is written, then rethrown as SimulationError (naming the frame and checkpoint
// kept). An interruption returns normally with status "interrupted" and `signal` set.
RunResult run_case(const Case& c, const RunOptions& options);

// git_revision(): io/run_record.hpp

}  // namespace gransph
