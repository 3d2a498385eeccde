#include "solver/run.hpp"

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <limits>
#include <optional>
#include <tuple>
#include <unistd.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <omp.h>

#include "case/geometry.hpp"
#include "core/error.hpp"
#include "diagnostics/diagnostics.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/vtu_writer.hpp"
#include "solver/solver.hpp"

#ifndef GRANSPH_GIT_REVISION
#define GRANSPH_GIT_REVISION "unknown"
#endif

namespace gransph {

namespace fs = std::filesystem;

std::string git_revision() { return GRANSPH_GIT_REVISION; }

namespace {

const std::string diagnostics_header =
    "time,front_position,runout,max_speed,kinetic_energy,max_height,stress_free_fraction\n";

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

void check_writable(const fs::path& dir) {
  write_file_atomically(dir / ".write-test", "");
  std::error_code ec;
  fs::remove(dir / ".write-test", ec);
}

void prepare_output(const fs::path& dir, const std::string& name, bool overwrite) {
  std::error_code ec;
  if (fs::exists(dir / "run.json", ec) || fs::exists(dir / (name + ".pvd"), ec) ||
      fs::exists(dir / "checkpoint_A.bin", ec) || fs::exists(dir / "checkpoint_B.bin", ec)) {
    if (!overwrite)
      throw Error(dir.string() + " holds the output of an earlier run; use --overwrite to replace it, --restart to "
                                 "continue it, or --out DIR");
    for (const char* f : {"run.json", "diagnostics.csv", "deposit_profile.csv", "shear.csv", "checkpoint_A.bin",
                          "checkpoint_B.bin"})
      fs::remove(dir / f, ec);
    fs::remove(dir / (name + ".pvd"), ec);
    fs::remove_all(dir / "frames", ec);
    fs::remove_all(dir / "png", ec);
  }
  fs::create_directories(dir / "frames", ec);
  if (ec) throw Error("cannot create the output folder " + (dir / "frames").string() + ": " + ec.message());
  check_writable(dir);
}

// --- signals: the first SIGINT/SIGTERM asks the loop to stop cleanly, a second exits at once ---
volatile std::sig_atomic_t g_signal = 0;

extern "C" void on_stop_signal(int sig) {
  if (g_signal != 0) {
    const char msg[] = "\ngransph: second signal: exiting now; every finished frame is intact, restart from the last "
                       "checkpoint with --restart\n";
    [[maybe_unused]] auto r = ::write(2, msg, sizeof msg - 1);
    ::_exit(128 + sig);
  }
  g_signal = sig;
  const char msg[] = "\ngransph: interrupted: finishing the current step, writing the frames due and a checkpoint "
                     "(signal again to exit at once)\n";
  [[maybe_unused]] auto r = ::write(2, msg, sizeof msg - 1);
}

class SignalGuard {
 public:
  explicit SignalGuard(bool enable) : enabled_(enable) {
    g_signal = 0;
    if (!enabled_) return;
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    ::sigaction(SIGINT, &sa, &old_int_);
    ::sigaction(SIGTERM, &sa, &old_term_);
  }
  ~SignalGuard() {
    if (!enabled_) return;
    ::sigaction(SIGINT, &old_int_, nullptr);
    ::sigaction(SIGTERM, &old_term_, nullptr);
  }
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;

 private:
  bool enabled_;
  struct sigaction old_int_ {}, old_term_ {};
};

// Leftovers of a process killed mid-write (".name.tmpPID"), and frames past the checkpoint.
void remove_stale_files(const fs::path& dir, const std::string& name, int first_stale_frame) {
  std::error_code ec;
  const std::string prefix = name + "_";
  for (const fs::path& d : {dir, dir / "frames"}) {
    std::vector<fs::path> stale;
    for (fs::directory_iterator it(d, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string f = it->path().filename().string();
      bool is_stale = f.size() > 1 && f[0] == '.' && f.find(".tmp") != std::string::npos;
      if (d == dir / "frames" && f.size() == prefix.size() + 10 && f.compare(0, prefix.size(), prefix) == 0 &&
          f.compare(f.size() - 4, 4, ".vtu") == 0) {
        const std::string digits = f.substr(prefix.size(), 6);
        if (digits.find_first_not_of("0123456789") == std::string::npos && std::stoi(digits) >= first_stale_frame)
          is_stale = true;
      }
      if (is_stale) stale.push_back(it->path());
    }
    for (const auto& f : stale) fs::remove(f, ec);
  }
}

template <int Dim>
struct Loaded {
  Checkpoint<Dim> ck;
  fs::path file;
  int slot = 0;
};

// The newest valid checkpoint in `dir`; a damaged or foreign one is reported and skipped.
template <int Dim>
Loaded<Dim> load_newest_checkpoint(const fs::path& dir, const Case& c,
                                   const std::function<void(const std::string&)>& warn) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw Error("cannot restart: " + dir.string() + " is not a folder (the output folder of an earlier run)");
  const std::uint64_t hash = case_hash(c);
  std::vector<Loaded<Dim>> valid;
  std::vector<std::string> problems;
  for (int slot = 0; slot < 2; ++slot) {
    const fs::path f = checkpoint_path(dir, slot);
    if (!fs::exists(f, ec)) continue;
    try {
      valid.push_back({read_checkpoint<Dim>(f, hash), f, slot});
    } catch (const CheckpointError& e) {
      problems.push_back(e.what());
    }
  }
  if (valid.empty()) {
    if (problems.empty())
      throw Error("cannot restart: " + dir.string() + " holds no checkpoint (" +
                  checkpoint_path(dir, 0).filename().string() + " or " + checkpoint_path(dir, 1).filename().string() +
                  ")");
    std::string all;
    for (const auto& p : problems) all += (all.empty() ? "" : "; ") + p;
    throw Error("cannot restart: no usable checkpoint: " + all);
  }
  std::size_t best = 0;
  for (std::size_t i = 1; i < valid.size(); ++i)
    if (valid[i].ck.steps > valid[best].ck.steps) best = i;
  if (warn)
    for (const auto& p : problems)
      warn(fmt::format("refusing checkpoint {}; using {} (t = {:.6g} s) instead", p, valid[best].file.string(),
                       valid[best].ck.time));
  return std::move(valid[best]);
}



template <int Dim>
RunResult run(const Case& c, const RunOptions& options) {
  RunResult result;
  result.out_dir = options.out_dir.empty() ? fs::path("output") / c.name : options.out_dir;
  const fs::path dir = result.out_dir;

  std::optional<Loaded<Dim>> restart;
  if (options.restart) {
    restart = load_newest_checkpoint<Dim>(dir, c, options.on_warning);
    const Checkpoint<Dim>& ck = restart->ck;
    const std::string ck_header = ck.diagnostics_csv.substr(0, ck.diagnostics_csv.find('\n') + 1);
    if (ck_header != diagnostics_header)
      throw Error(fmt::format("cannot restart: the checkpoint's diagnostics.csv has the columns {}, this gransph "
                              "writes {} (a checkpoint of an older gransph); run the case again with --overwrite",
                              ck_header.substr(0, ck_header.size() - 1),
                              diagnostics_header.substr(0, diagnostics_header.size() - 1)));
    if (ck.finished && c.end_time <= ck.time + 1e-12 * std::max(1.0, c.end_time))
      throw Error(fmt::format("nothing to restart: the run in {} already finished ({}) at t = {:.6g} s; raise "
                              "case.end_time to continue it, or use --overwrite to run it again",
                              dir.string(), ck.stop_reason, ck.time));
    std::error_code ec;
    fs::create_directories(dir / "frames", ec);
    if (ec) throw Error("cannot create the output folder " + (dir / "frames").string() + ": " + ec.message());
    check_writable(dir);
    remove_stale_files(dir, c.name, ck.frames);
  } else {
    prepare_output(dir, c.name, options.overwrite);
  }

  const auto wall_start = std::chrono::steady_clock::now();
  const double wall_before = restart ? restart->ck.wall_seconds : 0.0;
  auto wall = [&] {
    return wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  };

  Solver<Dim> solver(c);
  const Particles<Dim>& p = solver.particles();
  result.material_particles = p.n_material;
  result.boundary_particles = p.n_boundary();
  const bool shear = c.setup_kind == Setup::simple_shear;
  const double dx = c.particle_spacing;
  const double gap = solver.kernel().support();
  // Measured on the initial particles: the restored ones have moved.
  FrontGeometry front_geometry;
  if (Dim == 3 && c.column_shape == ColumnShape::cylinder) {
    front_geometry.radial = true;
    std::tie(front_geometry.x_axis, front_geometry.z_axis) = cylinder_axis(c);
  }
  const double initial_front = front_position(p, dx, gap, front_geometry);

  // Flowing: faster than twice the speed the case calls rest, so that particles jittering about
  // rest do not count and the flowing set empties as the run comes to rest.
  const StressFreeTest stress_free = stress_free_test(solver.material(), 2.0 * c.rest_speed);

  PvdFile pvd(dir / (c.name + ".pvd"));
  std::string diagnostics = diagnostics_header;
  std::string shear_csv = "time,shear_strain,shear_stress,sigma_xx,sigma_yy,sigma_zz,I1,sqrt_J2,plastic_strain\n";
  double rest_since = -1.0, output_seconds = 0.0;
  int next_frame = 1, restarts = 0;
  const std::uint64_t hash = case_hash(c);

  if (restart) {
    Checkpoint<Dim>& ck = restart->ck;
    solver.restore({ck.time, ck.last_dt, ck.steps}, std::move(ck.particles));
    pvd = PvdFile(dir / (c.name + ".pvd"), ck.pvd_frames);
    diagnostics = ck.diagnostics_csv;
    shear_csv = ck.shear_csv;
    rest_since = ck.rest_since;
    next_frame = ck.next_frame;
    result.frames = ck.frames;
    restarts = ck.restarts + 1;
    result.restarted_from = ck.time;
    result.checkpoint = restart->file;
    result.checkpoint_time = ck.time;
  }
  // The slot the next checkpoint goes to: never the one holding the newest valid checkpoint.
  int next_slot = restart ? 1 - restart->slot : 0;
  const double eps = 1e-12 * std::max(1.0, c.end_time);
  auto next_checkpoint_after = [&](double t) {
    return c.checkpoint_interval > 0 ? (std::floor(t / c.checkpoint_interval + 1e-9) + 1.0) * c.checkpoint_interval
                                     : std::numeric_limits<double>::infinity();
  };
  double next_checkpoint = next_checkpoint_after(solver.time());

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
    if (!result.checkpoint.empty())
      j["checkpoint"] = {{"file", result.checkpoint.filename().string()}, {"time", result.checkpoint_time}};
    if (restarts > 0) j["restarts"] = restarts, j["restarted_from_time"] = result.restarted_from;
    if (!options.command_line.empty()) j["command_line"] = options.command_line;
    write_file_atomically(dir / "run.json", j.dump(2) + "\n");
  };

  auto write_checkpoint_now = [&](bool finished) {
    Checkpoint<Dim> ck;
    ck.case_hash = hash;
    const SolverState st = solver.state();
    ck.time = st.time, ck.last_dt = st.last_dt, ck.steps = st.steps;
    ck.next_frame = next_frame;
    ck.frames = result.frames;
    ck.rest_since = rest_since;
    ck.wall_seconds = wall();
    ck.restarts = restarts;
    ck.finished = finished;
    ck.stop_reason = result.stop_reason;
    ck.pvd_frames = pvd.frames();
    ck.diagnostics_csv = diagnostics;
    ck.shear_csv = shear_csv;
    ck.particles = p;
    const fs::path file = checkpoint_path(dir, next_slot);
    write_checkpoint(file, ck);
    next_slot = 1 - next_slot;
    result.checkpoint = file;
    result.checkpoint_time = st.time;
  };

  auto write_frame = [&]() {
    const double t0 = omp_get_wtime();
    const std::string file = fmt::format("frames/{}_{:06d}.vtu", c.name, result.frames);
    write_vtu(dir / file, p, {solver.time(), dx, c.inclination});
    pvd.add(solver.time(), file);
    const FrameDiagnostics d = measure(p, solver.time(), dx, gap, initial_front, stress_free, front_geometry);
    // stress_free_fraction: an empty cell when nothing flows (undefined, not 0)
    const std::string sf = std::isnan(d.stress_free_fraction) ? "" : fmt::format("{:.6g}", d.stress_free_fraction);
    diagnostics += fmt::format("{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{}\n", d.time, d.front_position, d.runout,
                               d.max_speed, d.kinetic_energy, d.max_height, sf);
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
      for (const auto& q : deposit_profile(p, solver.kernel(), dx, gap)) profile += fmt::format("{:.9g},{:.9g}\n", q.x, q.height);
      write_file_atomically(dir / "deposit_profile.csv", profile);
    }
    write_run_json(status);
  };

  const SignalGuard signals(options.handle_signals);
  auto progress = [&](bool finished) {
    if (options.on_progress) options.on_progress({solver.time(), c.end_time, wall(), solver.steps(), finished});
  };
  try {
    write_run_json("running");
    if (restart) {
      // The pvd and the tables as of the checkpoint (an interrupted run may have written more).
      pvd.write();
      write_file_atomically(dir / "diagnostics.csv", diagnostics);
      if (shear) write_file_atomically(dir / "shear.csv", shear_csv);
    } else {
      write_frame();
      write_checkpoint_now(false);  // a good state to come back to, whatever happens next
    }
    const double end = c.end_time;
    while (true) {
      const double t_out = std::min(end, next_frame * c.output_interval);
      // Land exactly on output times, without a sliver of a step.
      const double stable = solver.stable_dt();
      const double remaining = t_out - solver.time();
      double dt = stable;
      if (remaining <= stable) dt = remaining;
      else if (remaining < 2.0 * stable) dt = 0.5 * remaining;
      if (!(dt > 1e-14 * std::max(1.0, end))) {
        // Name the particle that drives the step down: the largest acceleration (or speed).
        std::size_t worst = 0;
        double amax = -1, umax = 0;
        for (std::size_t a = 0; a < p.n_material; ++a) {
          const double an = p.a[a].norm();
          if (!(an <= amax)) amax = an, worst = a;  // NaN wins
          umax = std::max(umax, p.u[a].norm());
        }
        throw SimulationError(fmt::format(
            "at t = {:.6g} s (step {}): the time step collapsed to {:.3g} s; particle {} has acceleration "
            "|a| = {:.3g} m/s^2 (largest speed {:.3g} m/s); likely cause: the run became unstable — lower "
            "numerics.cfl / numerics.cfl_force or refine numerics.particle_spacing",
            solver.time(), solver.steps() + 1, dt, p.n_material ? p.id[worst] : -1, amax, umax));
      }
      solver.step(dt);
      progress(false);
      bool stop = false;
      if (solver.time() >= t_out - eps) {
        const FrameDiagnostics d = write_frame();
        ++next_frame;
        if (t_out >= end) {
          result.stop_reason = "end_time";
          stop = true;
        } else if (c.stop_at_rest && !shear) {
          if (d.bulk_max_speed < c.rest_speed) {
            if (rest_since < 0) rest_since = solver.time();
            if (solver.time() - rest_since >= c.rest_duration - 1e-12) {
              result.stop_reason = "at_rest";
              stop = true;
            }
          } else {
            rest_since = -1.0;
          }
        }
      }
      if (stop) break;
      const int sig = g_signal != 0 ? static_cast<int>(g_signal)
                      : (options.interrupt_after_steps > 0 && solver.steps() >= options.interrupt_after_steps)
                          ? SIGINT
                          : 0;
      if (sig != 0) {
        write_checkpoint_now(false);
        progress(true);
        result.signal = sig;
        result.stop_reason = sig == SIGTERM ? "SIGTERM" : sig == SIGINT ? "SIGINT" : fmt::format("signal {}", sig);
        finish("interrupted");
        return result;
      }
      if (solver.time() >= next_checkpoint - eps) {
        write_checkpoint_now(false);
        next_checkpoint = next_checkpoint_after(solver.time());
      }
    }
    write_checkpoint_now(true);
    progress(true);
    finish("completed");
  } catch (const SimulationError& e) {
    progress(true);
    // The failed state is not checkpointed: the newest checkpoint is the last good state.
    std::string kept = "; kept: ";
    if (result.frames > 0) {
      const auto& last = pvd.frames().back();
      kept += fmt::format("the last good frame {} (t = {:.6g} s)", last.second, last.first);
    }
    if (!result.checkpoint.empty())
      kept += fmt::format(" and the checkpoint {} (t = {:.6g} s)", (dir / result.checkpoint.filename()).string(),
                          result.checkpoint_time);
    result.stop_reason = e.what();
    try {
      finish(std::string("failed: ") + e.what());
    } catch (const Error& e2) {
      if (options.on_warning) options.on_warning(e2.what());
    }
    throw SimulationError(e.what() + kept);
  } catch (const Error& e) {
    // An output failure (disk full, folder gone): say so in run.json if that can still be written.
    progress(true);
    result.stop_reason = e.what();
    try {
      write_run_json(std::string("failed: ") + e.what());
    } catch (const Error&) {
    }
    throw;
  }
  return result;
}

}  // namespace

RunResult run_case(const Case& c, const RunOptions& options) {
  return c.dimension == 3 ? run<3>(c, options) : run<2>(c, options);
}

}  // namespace gransph
