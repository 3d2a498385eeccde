// gransph: run, check and render granular-flow cases.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <unistd.h>

#include <omp.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "case/case.hpp"
#include "material/material.hpp"
#include "core/error.hpp"
#include "parallel/communicator.hpp"
#include "solver/run.hpp"

#ifdef GRANSPH_HAVE_RENDER
#include "gransph/render/render.hpp"
#include "gransph/render/report.hpp"
#include "gransph/render/slip.hpp"
#endif

namespace {

gransph::Overrides parse_overrides(const std::vector<std::string>& sets) {
  gransph::Overrides out;
  for (const auto& s : sets) out.push_back(gransph::parse_override(s));
  return out;
}

// The progress line on stderr: in place on a terminal (twice a second), a line every 10 s otherwise.
class Progress {
 public:
  explicit Progress(bool quiet) : quiet_(quiet), tty_(::isatty(2)) {}
  void operator()(const gransph::RunProgress& p) {
    if (quiet_) return;
    if (!started_) {  // the first call sets the baseline (also after a restart): no rate yet
      started_ = true;
      last_ = p.wall_seconds, last_steps_ = p.steps, last_t_ = p.time;
      return;
    }
    const double every = tty_ ? 0.5 : 10.0;
    if (!p.finished && p.wall_seconds - last_ < every) return;
    if (p.wall_seconds > last_) {
      const double dt = std::max(p.wall_seconds - last_, 1e-9);
      const double rate = (p.steps - last_steps_) / dt, sim_rate = (p.time - last_t_) / dt;
      last_ = p.wall_seconds, last_steps_ = p.steps, last_t_ = p.time;
      const double eta = sim_rate > 0 ? (p.end_time - p.time) / sim_rate : 0.0;
      const std::string line = fmt::format("t = {:.4f} / {:.4f} s | step {} | {:.3g} steps/s | ETA {:.0f} s", p.time,
                                           p.end_time, p.steps, rate, eta);
      std::fprintf(stderr, tty_ ? "\r%-78s" : "%s\n", line.c_str());
    }
    if (p.finished && tty_) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }

 private:
  bool quiet_, tty_, started_ = false;
  double last_ = 0, last_t_ = 0;
  long last_steps_ = 0;
};

int gransph_main(int argc, char** argv);

}  // namespace

// Under mpirun every rank runs the same command (parallel/communicator.hpp); rank 0 speaks.
int main(int argc, char** argv) {
  gransph::Communicator::init(argc, argv);
  const int code = gransph_main(argc, argv);
  gransph::Communicator::finalize();
  return code;
}

namespace {

int gransph_main(int argc, char** argv) {
  const gransph::Communicator& world = gransph::Communicator::world();
  const bool speaks = world.rank() == 0;
  bool in_run = false;
  CLI::App app{"gransph: SPH simulation of granular flows (Ikari & Gotoh 2016 elastic–plastic model)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("gransph ") + gransph::git_revision());

  std::string case_file;
  std::vector<std::string> sets;
  gransph::RunOptions run_opts;
  std::string out_dir;
  int threads = 0;
  bool quiet = false;
#ifdef GRANSPH_HAVE_RENDER
  bool render_after = false;
#endif

  auto* run = app.add_subcommand("run", "run a case: VTU frames, pvd, diagnostics, deposit profile, run.json");
  run->add_option("CASE", case_file, "case file (TOML)")->required();
  run->add_option("--out", out_dir, "output folder (default: output/<case name>)");
  run->add_option("--threads", threads, "OpenMP threads (default: all cores)")->check(CLI::Range(1, 1024));
  run->add_option("--set", sets, "override a case key: section.key=value (repeatable)");
  run->add_flag("--quiet", quiet, "no progress line");
  run->add_flag("--overwrite", run_opts.overwrite, "replace the output of an earlier run in the output folder");
  std::string restart_dir;
  run->add_option("--restart", restart_dir,
                  "continue the run in this output folder from its newest valid checkpoint (same case and --set; "
                  "case.end_time may be raised, and numerics.cfl, cfl_viscous, cfl_force changed: after a blow-up)");
#ifdef GRANSPH_HAVE_RENDER
  run->add_flag("--render", render_after,
                "render the PNG sequences (plastic strain on a log scale, and speed) and their mp4s after the run");
#endif

  auto* check = app.add_subcommand("check", "validate a case and print it resolved (every key and default)");
  check->add_option("CASE", case_file, "case file (TOML)")->required();
  check->add_option("--set", sets, "override a case key: section.key=value (repeatable)");

  auto* schema = app.add_subcommand("schema", "print every case-file key: type, unit, default, allowed values");
  bool markdown = false;
  schema->add_flag("--markdown", markdown, "as the Markdown tables of cases/README.md");

#ifdef GRANSPH_HAVE_RENDER
  gransph::render::Options render_opts;
  auto* render = app.add_subcommand("render", "render a run's frames to PNG sequences (off-screen, no X server)");
  gransph::render::add_options(*render, render_opts);
  gransph::render::ReportOptions report_opts;
  auto* report = app.add_subcommand("report", "plots (PNG) and report.md of verification/validation runs against references");
  gransph::render::add_report_options(*report, report_opts);
  gransph::render::SlipOptions slip_opts;
  auto* slip = app.add_subcommand("slip", "a 2D run's slip surfaces per frame (VTP, CSV, pvd) and the onset's failure plane (run.json)");
  gransph::render::add_slip_options(*slip, slip_opts);
#endif

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; any bad command line 2, as for any other bad input.
    return app.exit(e) == 0 ? 0 : 2;
  }

  try {
    if (*schema && markdown) {
      std::string section;
      for (const auto& k : gransph::schema_documentation()) {
        if (k.section != section) {
          section = k.section;
          std::cout << fmt::format("\n### [{}]\n\n| key | type | unit | default | allowed | meaning |\n|---|---|---|---|---|---|\n", section);
        }
        auto cell = [](std::string t) {  // a '|' inside a cell would end it
          for (std::size_t at = 0; (at = t.find('|', at)) != std::string::npos; at += 2) t.insert(at, "\\");
          return t;
        };
        std::cout << fmt::format("| `{}` | {} | {} | {} | {} | {} |\n", k.key, k.type, k.unit, cell(k.default_value),
                                 cell(k.allowed), cell(k.doc));
      }
      return 0;
    }
    if (*schema) {
      for (const auto& k : gransph::schema_documentation())
        std::cout << fmt::format("{}.{}  ({}{})  default: {}  allowed: {}\n    {}\n", k.section, k.key, k.type,
                                 k.unit.empty() ? "" : ", " + k.unit, k.default_value, k.allowed, k.doc);
      return 0;
    }
    if (*check) {
      const gransph::Case c = gransph::load_case(case_file, parse_overrides(sets));
      std::cout << gransph::to_toml(c);
      // What the model carries in slow steady shear, and the steepest bed a cohesionless layer rests on.
      const auto m = gransph::Material::from_case(c);
      std::cout << fmt::format("\n# material: {}; flowing friction (slow simple shear) {:.4g} = tan {:.4g} deg; "
                               "arrest angle {:.4g} deg\n", m.name(), m.flowing_friction(), m.arrest_angle(),
                               m.arrest_angle());
      return 0;
    }
    if (*run) {
      const gransph::Case c = gransph::load_case(case_file, parse_overrides(sets));
      if (!restart_dir.empty()) {
        if (!out_dir.empty() && out_dir != restart_dir)
          throw gransph::Error("--restart " + restart_dir + " and --out " + out_dir + " name different folders; give one");
        if (run_opts.overwrite) throw gransph::Error("--restart continues a run and --overwrite replaces it; give one");
        out_dir = restart_dir;
        run_opts.restart = true;
      }
      if (world.parallel()) {
        if (c.setup_kind == gransph::Setup::simple_shear)
          throw gransph::Error(fmt::format("simple shear runs on one rank only (started with {} ranks): run it "
                                           "without mpirun", world.size()));
      }
      quiet = quiet || !speaks;
      run_opts.out_dir = out_dir;
      run_opts.handle_signals = true;
      if (threads > 0) omp_set_num_threads(threads);
      run_opts.on_progress = Progress(quiet);
      run_opts.on_warning = [](const std::string& w) { std::cerr << "gransph: warning: " << w << "\n"; };
      for (int i = 0; i < argc; ++i) run_opts.command_line += (i ? " " : "") + std::string(argv[i]);
      in_run = true;
      const gransph::RunResult r = gransph::run_case(c, run_opts);
      in_run = false;
      if (!speaks) return r.signal != 0 ? 128 + r.signal : 0;
      if (r.signal != 0) {
        std::cerr << fmt::format("{}: interrupted by {} at t = {:.6g} s after {} frames; checkpoint {}; continue with: "
                                 "gransph run {} --restart {}\n",
                                 c.name, r.stop_reason, r.simulated_time, r.frames, r.checkpoint.string(), case_file,
                                 r.out_dir.string());
        return 128 + r.signal;
      }
      if (!quiet)
        std::cerr << fmt::format("{}: {} ({}), {} frames, {} steps, {:.1f} s wall, {:.3g} particle-steps/s -> {}\n",
                                 c.name, r.status, r.stop_reason, r.frames, r.steps, r.wall_seconds,
                                 r.particle_steps_per_second, r.out_dir.string());
#ifdef GRANSPH_HAVE_RENDER
      if (c.slip_surfaces && c.dimension == 3) {
        if (!quiet)
          std::cerr << "gransph: note: no slip surfaces: they are extracted from 2D runs only (case.slip_surfaces = "
                       "false skips this note)\n";
      } else if (c.slip_surfaces) {
        gransph::render::SlipOptions so;
        so.out_dir = r.out_dir.string();
        so.threshold = c.slip_threshold;
        so.quiet = quiet;
        try {
          gransph::render::extract_slip_surfaces(so);
        } catch (const std::exception& e) {
          throw std::runtime_error(std::string("the run is complete, but its slip surfaces failed: ") + e.what());
        }
      }
      if (render_after) {
        gransph::render::Options ro;
        ro.out_dir = r.out_dir.string();
        ro.quiet = quiet;
        ro.mp4 = true;
        // A log scale shows the slip surfaces (plastic strain ~0.1–1) under the basal shear
        // (~10) that dominates a linear one.
        ro.log = true;
        return gransph::render::run(ro);
      }
#else
      if (c.slip_surfaces && !quiet)
        std::cerr << "gransph: note: no slip surfaces: this gransph was built without the renderer's library "
                     "(GRANSPH_RENDER=OFF), which extracts them\n";
#endif
      return 0;
    }
#ifdef GRANSPH_HAVE_RENDER
    if (*render) return gransph::render::run(render_opts);
    if (*report) return gransph::render::run_report(report_opts);
    if (*slip) return gransph::render::extract_slip_surfaces(slip_opts), 0;
#endif
  } catch (const gransph::SimulationError& e) {
    // Under MPI raised on every rank together (Solver::raise_held).
    if (speaks) std::cerr << "gransph: simulation failed: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    // An error of one rank during a run under MPI: the others wait for it in a collective call.
    const bool all_ranks = !in_run || dynamic_cast<const gransph::AllRanksError*>(&e);
    if (world.parallel() && !all_ranks) world.abort(std::string("error: ") + e.what(), 2);
    if (speaks) std::cerr << "gransph: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}

}  // namespace
