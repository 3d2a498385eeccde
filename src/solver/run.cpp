#include "solver/run.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <unistd.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <omp.h>

#include "core/error.hpp"
#include "diagnostics/diagnostics.hpp"
#include "io/atomic_file.hpp"
#include "io/vtu_writer.hpp"
#include "solver/solver.hpp"

#ifndef GRANSPH_GIT_REVISION
#define GRANSPH_GIT_REVISION "unknown"
#endif

namespace gransph {

namespace fs = std::filesystem;

std::string git_revision() { return GRANSPH_GIT_REVISION; }

namespace {

nlohmann::json to_json(const toml::table& t) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [k, v] : t) {
    const std::string key(k.str());
    if (auto* sub = v.as_table()) j[key] = to_json(*sub);
    else if (v.is_floating_point()) j[key] = v.as_floating_point()->get();
    else if (v.is_integer()) j[key] = v.as_integer()->get();
    else if (v.is_boolean()) j[key] = v.as_boolean()->get();
    else if (v.is_string()) j[key] = v.as_string()->get();
  }
  return j;
}

void prepare_output(const fs::path& dir, const std::string& name, bool overwrite) {
  std::error_code ec;
  if (fs::exists(dir / "run.json", ec) || fs::exists(dir / (name + ".pvd"), ec)) {
    if (!overwrite)
      throw Error(dir.string() + " holds the output of an earlier run; use --overwrite to replace it, or --out DIR");
    for (const char* f : {"run.json", "diagnostics.csv", "deposit_profile.csv", "shear.csv"}) fs::remove(dir / f, ec);
    fs::remove(dir / (name + ".pvd"), ec);
    fs::remove_all(dir / "frames", ec);
    fs::remove_all(dir / "png", ec);
  }
  fs::create_directories(dir / "frames", ec);
  if (ec) throw Error("cannot create the output folder " + (dir / "frames").string() + ": " + ec.message());
  // Writable?
  write_file_atomically(dir / ".write-test", "");
  fs::remove(dir / ".write-test", ec);
}

class Progress {
 public:
  Progress(bool quiet, double end_time) : quiet_(quiet), tty_(::isatty(2)), end_(end_time) {}
  void update(double t, long steps, double wall, bool force = false) {
    if (quiet_) return;
    const double every = tty_ ? 0.5 : 10.0;
    if (!force && wall - last_ < every) return;
    const double rate = (steps - last_steps_) / std::max(wall - last_, 1e-9);
    const double sim_rate = (t - last_t_) / std::max(wall - last_, 1e-9);
    last_ = wall, last_steps_ = steps, last_t_ = t;
    const double eta = sim_rate > 0 ? (end_ - t) / sim_rate : 0.0;
    const std::string line = fmt::format("t = {:.4f} / {:.4f} s | step {} | {:.3g} steps/s | ETA {:.0f} s", t, end_,
                                         steps, rate, eta);
    std::fprintf(stderr, tty_ ? "\r%-78s" : "%s\n", line.c_str());
    std::fflush(stderr);
  }
  void finish() {
    if (!quiet_ && tty_) std::fprintf(stderr, "\n");
  }

 private:
  bool quiet_, tty_;
  double end_, last_ = -1e9, last_t_ = 0;
  long last_steps_ = 0;
};

}  // namespace

RunResult run_case(const Case& c, const RunOptions& options) {
  if (options.threads > 0) omp_set_num_threads(options.threads);
  RunResult result;
  result.out_dir = options.out_dir.empty() ? fs::path("output") / c.name : options.out_dir;
  const fs::path dir = result.out_dir;
  prepare_output(dir, c.name, options.overwrite);

  const auto wall_start = std::chrono::steady_clock::now();
  auto wall = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count(); };

  Solver solver(c);
  const Particles& p = solver.particles();
  result.material_particles = p.n_material;
  result.boundary_particles = p.n_boundary();
  const bool shear = c.setup == "simple_shear";
  const double dx = c.particle_spacing;
  const double gap = solver.kernel().support();
  const double initial_front = front_position(p, dx, gap);

  PvdFile pvd(dir / (c.name + ".pvd"));
  std::string diagnostics = "time,front_position,runout,max_speed,kinetic_energy,max_height\n";
  std::string shear_csv = "time,shear_strain,shear_stress,sigma_xx,sigma_yy,sigma_zz,I1,sqrt_J2,plastic_strain\n";
  double rest_since = -1.0, output_seconds = 0.0;

  auto write_run_json = [&](const std::string& status) {
    nlohmann::json j;
    j["status"] = status;
    j["stop_reason"] = result.stop_reason;
    j["case_file"] = c.file;
    j["case"] = to_json(c.resolved);
    j["material_particles"] = result.material_particles;
    j["boundary_particles"] = result.boundary_particles;
    j["steps"] = solver.steps();
    j["simulated_time"] = solver.time();
    j["wall_seconds"] = result.wall_seconds;
    j["particle_steps_per_second"] = result.particle_steps_per_second;
    j["threads"] = omp_get_max_threads();
    j["git_revision"] = git_revision();
    j["frames"] = result.frames;
    j["frame_of_reference"] = "world: x horizontal, y vertical up; the bed is inclined by bed.inclination";
    j["p_wave_speed"] = solver.p_wave_speed();
    j["smoothing_length"] = solver.kernel().h();
    const PhaseTimes& t = solver.timers();
    j["phase_seconds"] = {{"neighbours", t.neighbours}, {"boundary", t.boundary}, {"stress", t.stress},
                          {"forces", t.forces},         {"integration", t.integration}, {"output", output_seconds}};
    if (!options.command_line.empty()) j["command_line"] = options.command_line;
    write_file_atomically(dir / "run.json", j.dump(2) + "\n");
  };

  auto write_frame = [&]() {
    const double t0 = omp_get_wtime();
    const std::string file = fmt::format("frames/{}_{:06d}.vtu", c.name, result.frames);
    write_vtu(dir / file, p, {solver.time(), dx, c.inclination});
    pvd.add(solver.time(), file);
    const FrameDiagnostics d = measure(p, solver.time(), dx, gap, initial_front);
    diagnostics += fmt::format("{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", d.time, d.front_position, d.runout,
                               d.max_speed, d.kinetic_energy, d.max_height);
    write_file_atomically(dir / "diagnostics.csv", diagnostics);
    if (shear) {
      const ShearDiagnostics s = measure_shear(p, c.shear_rate * solver.time());
      shear_csv += fmt::format("{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", solver.time(),
                               s.shear_strain, s.shear_stress, s.sigma_xx, s.sigma_yy, s.sigma_zz, s.I1, s.sqrt_J2,
                               s.plastic_strain);
      write_file_atomically(dir / "shear.csv", shear_csv);
    }
    ++result.frames;
    output_seconds += omp_get_wtime() - t0;
    return d;
  };

  auto finish = [&](const std::string& status) {
    result.status = status;
    result.steps = solver.steps();
    result.simulated_time = solver.time();
    result.wall_seconds = wall();
    result.particle_steps_per_second =
        result.wall_seconds > 0 ? static_cast<double>(p.n_material) * solver.steps() / result.wall_seconds : 0.0;
    if (!shear) {
      std::string profile = "x,height\n";
      for (const auto& q : deposit_profile(p, dx, gap)) profile += fmt::format("{:.9g},{:.9g}\n", q.x, q.height);
      write_file_atomically(dir / "deposit_profile.csv", profile);
    }
    write_run_json(status);
  };

  Progress progress(options.quiet, c.end_time);
  try {
    write_run_json("running");
    write_frame();
    int next_frame = 1;
    const double end = c.end_time;
    while (true) {
      const double t_out = std::min(end, next_frame * c.output_interval);
      // Land exactly on output times, without a sliver of a step.
      const double stable = solver.stable_dt();
      const double remaining = t_out - solver.time();
      double dt = stable;
      if (remaining <= stable) dt = remaining;
      else if (remaining < 2.0 * stable) dt = 0.5 * remaining;
      if (!(dt > 1e-14 * std::max(1.0, end)))
        throw SimulationError(fmt::format("at t = {:.6g} s: the time step collapsed to {:.3g} s (accelerations or "
                                          "velocities blew up)", solver.time(), dt));
      solver.step(dt);
      progress.update(solver.time(), solver.steps(), wall());
      if (solver.time() >= t_out - 1e-12 * std::max(1.0, end)) {
        const FrameDiagnostics d = write_frame();
        ++next_frame;
        if (t_out >= end) {
          result.stop_reason = "end_time";
          break;
        }
        if (c.stop_at_rest && !shear) {
          if (d.rms_speed < c.rest_speed) {
            if (rest_since < 0) rest_since = solver.time();
            if (solver.time() - rest_since >= c.rest_duration - 1e-12) {
              result.stop_reason = "at_rest";
              break;
            }
          } else {
            rest_since = -1.0;
          }
        }
      }
    }
    progress.update(solver.time(), solver.steps(), wall(), true);
    progress.finish();
    finish("completed");
  } catch (const SimulationError& e) {
    progress.finish();
    result.stop_reason = e.what();
    finish(std::string("failed: ") + e.what());
    throw;
  }
  return result;
}

}  // namespace gransph
