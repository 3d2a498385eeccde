#pragma once
// A whole run: the time loop with its output schedule and stop conditions, writing
// output/<case>/ — <name>.pvd, frames/<name>_NNNNNN.vtu, diagnostics.csv, deposit_profile.csv
// (shear.csv for simple shear) and run.json.
#include <filesystem>
#include <functional>
#include <string>

#include "case/case.hpp"

namespace gransph {

struct RunOptions {
  std::filesystem::path out_dir;  // empty: output/<case name>
  bool quiet = false;
  bool overwrite = false;  // replace the output of an earlier run in out_dir
  int threads = 0;         // 0: OpenMP's default
  std::string command_line;
};

struct RunResult {
  std::filesystem::path out_dir;
  std::string status;       // "completed" or why not
  std::string stop_reason;  // "end_time", "at_rest", or the error
  long steps = 0;
  double simulated_time = 0, wall_seconds = 0, particle_steps_per_second = 0;
  std::size_t material_particles = 0, boundary_particles = 0;
  int frames = 0;
};

// Runs the case; a simulation failure is reported in the result (status) after everything
// computed so far is written, then rethrown as SimulationError.
RunResult run_case(const Case& c, const RunOptions& options);

std::string git_revision();

}  // namespace gransph
