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

// run.json's figures: the one struct for them. The run fills it as it goes (solver/run.hpp's
// RunResult is this record plus the folder and the signal), and write_run_record writes it.
struct RunRecord {
  std::string status;       // "completed", "interrupted", or "failed: ..."
  std::string stop_reason;  // "end_time", "at_rest", "SIGINT"/"SIGTERM", or the error
  std::size_t material_particles = 0, boundary_particles = 0;
  long steps = 0;
  double simulated_time = 0, wall_seconds = 0, particle_steps_per_second = 0;
  // Wall seconds of the steps alone (this process; setup, frames and checkpoints not counted): the
  // stepping rate is material particles × steps / step_seconds.
  double step_seconds = 0;
  int frames = 0;
  double p_wave_speed = 0, smoothing_length = 0;
  std::map<std::string, double> phase_seconds;  // wall time per phase of the step, and "output"
  std::filesystem::path checkpoint;             // the newest checkpoint written (or kept); empty: none yet
  double checkpoint_time = -1;
  int restarts = 0;
  double restarted_from = -1;  // simulated time of the checkpoint continued from (-1: fresh run)
  std::string command_line;    // empty: not recorded
  TimeStepRecord time_step;    // which bound set the steps (run.json "time_step")
  int ranks = 1, rebalances = 0;  // MPI: ranks, and how often the slabs were cut anew (this process)
  // Under MPI, per rank (gathered as the run ends): seconds in the phases of the step, and in
  // collective calls (waits included). Empty on one rank.
  std::vector<double> rank_phase_seconds, rank_communication_seconds;
  // Under MPI, per rank: the peak resident set [bytes] as the time loop ends (before the deposit
  // profile gathers the particles on rank 0). Empty on one rank.
  std::vector<double> rank_peak_rss_bytes;
  std::vector<double> rank_particles, rank_ghosts;  // under MPI, per rank as the run ends: owned, ghosts
  std::vector<double> rank_bytes_sent;  // under MPI, per rank: Communicator::bytes_sent
  std::map<std::string, double> hazard_maps;  // on a DEM: the maps' volumes and the travel (io/hazard_maps.hpp)
};

// Writes dir/run.json; throws Error naming the file on failure.
void write_run_record(const std::filesystem::path& dir, const Case& c, const RunRecord& r);

std::string git_revision();

}  // namespace gransph
