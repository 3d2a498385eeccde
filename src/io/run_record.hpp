#pragma once
// The run record, run.json: what ran (the resolved case, the command line, the revision), how
// far it got and how fast. Rewritten atomically when the run starts ("running") and ends.
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "case/case.hpp"

namespace gransph {

// Which bound of docs/method.md §4 set the steps, and how close the others came (run.json
// "time_step"); counted from the start of this process (a restarted run: since the restart).
struct TimeStepRecord {
  long acoustic = 0, viscous = 0, force = 0, frame_time = 0;  // steps set by each (frame_time: shortened to a frame)
  double smallest_acoustic = INFINITY, smallest_viscous = INFINITY, smallest_force = INFINITY;  // [s]
  double dt_min = INFINITY, dt_max = 0;  // [s], the steps taken
  double density_ratio_min = INFINITY, density_ratio_max = 0;  // ρ/ρ₀ of the material, at the frames
};

struct RunRecord {
  std::string status, stop_reason;
  std::size_t material_particles = 0, boundary_particles = 0;
  long steps = 0;
  double simulated_time = 0, wall_seconds = 0, particle_steps_per_second = 0;
  int frames = 0;
  double p_wave_speed = 0, smoothing_length = 0;
  std::map<std::string, double> phase_seconds;  // wall time per phase of the step, and "output"
  std::filesystem::path checkpoint;             // empty: none yet
  double checkpoint_time = -1;
  int restarts = 0;
  double restarted_from = -1;
  std::string command_line;  // empty: not recorded
  TimeStepRecord time_step;
  double step_seconds = 0;  // RunResult::step_seconds
  int ranks = 1, rebalances = 0;  // MPI: ranks, and how often the slabs were cut anew (this process)
  std::vector<double> rank_phase_seconds, rank_communication_seconds;  // RunResult's
  std::vector<double> rank_peak_rss_bytes, rank_particles, rank_ghosts, rank_bytes_sent;  // RunResult's
  std::map<std::string, double> hazard_maps;  // on a DEM: the maps' volumes and the travel (io/hazard_maps.hpp)
};

// Writes dir/run.json; throws Error naming the file on failure.
void write_run_record(const std::filesystem::path& dir, const Case& c, const RunRecord& r);

std::string git_revision();

}  // namespace gransph
