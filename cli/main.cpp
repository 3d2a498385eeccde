// gransph: run, check and render granular-flow cases.
#include <cstdio>
#include <iostream>

#include <omp.h>

#include <fmt/format.h>

#include "case/case.hpp"
#include "core/error.hpp"
#include "material/material.hpp"
#include "options.hpp"
#include "parallel/communicator.hpp"
#include "progress.hpp"
#include "solver/run.hpp"

namespace {

using gransph::Communicator;

// Every subcommand and the values its flags fill.
struct Commands {
  CLI::App* run = nullptr;
  CLI::App* check = nullptr;
  CLI::App* schema = nullptr;
  CLI::App* slip = nullptr;
  CLI::App* render = nullptr;
  CLI::App* report = nullptr;
  std::string case_file, out_dir, restart_dir;
  std::vector<std::string> sets;
  gransph::RunOptions run_opts;
  int threads = 0;
  bool quiet = false, markdown = false, render_after = false;
  gransph::analysis::SlipOptions slip_opts;
  gransph::analysis::ReportOptions report_opts;
#ifdef GRANSPH_HAVE_RENDER
  gransph::render::Options render_opts;
#endif
};

void add_run_command(CLI::App& app, Commands& c) {
  c.run = app.add_subcommand("run", "run a case: VTU frames, pvd, diagnostics, deposit profile, run.json");
  c.run->add_option("CASE", c.case_file, "case file (TOML)")->required();
  c.run->add_option("--out", c.out_dir, "output folder (default: output/<case name>)");
  c.run->add_option("--threads", c.threads, "OpenMP threads (default: all cores)")->check(CLI::Range(1, 1024));
  c.run->add_option("--set", c.sets, "override a case key: section.key=value (repeatable)");
  c.run->add_flag("--quiet", c.quiet, "no progress line");
  c.run->add_flag("--overwrite", c.run_opts.overwrite, "replace the output of an earlier run in the output folder");
  c.run->add_option("--restart", c.restart_dir,
                    "continue the run in this output folder from its newest valid checkpoint (same case and --set; "
                    "case.end_time may be raised, and numerics.cfl, cfl_viscous, cfl_force changed: after a blow-up)");
#ifdef GRANSPH_HAVE_RENDER
  c.run->add_flag("--render", c.render_after,
                  "render the PNG sequences (plastic strain on a log scale, and speed) and their mp4s after the run");
#endif
}

void add_commands(CLI::App& app, Commands& c) {
  add_run_command(app, c);
  c.check = app.add_subcommand("check", "validate a case and print it resolved (every key and default)");
  c.check->add_option("CASE", c.case_file, "case file (TOML)")->required();
  c.check->add_option("--set", c.sets, "override a case key: section.key=value (repeatable)");
  c.schema = app.add_subcommand("schema", "print every case-file key: type, unit, default, allowed values");
  c.schema->add_flag("--markdown", c.markdown, "as the Markdown tables of cases/README.md");
  c.slip = app.add_subcommand("slip", "a run's slip surfaces per frame (VTP: lines in 2D, with a CSV; surfaces in 3D; pvd) and the onset's failure plane (run.json)");
  gransph::cli::add_slip_options(*c.slip, c.slip_opts);
#ifdef GRANSPH_HAVE_RENDER
  c.render = app.add_subcommand("render", "render a run's frames to PNG sequences (off-screen, no X server)");
  gransph::cli::add_render_options(*c.render, c.render_opts);
  c.report = app.add_subcommand("report", "plots (PNG) and report.md of verification/validation runs against references");
  gransph::cli::add_report_options(*c.report, c.report_opts);
#endif
}

gransph::Overrides parse_overrides(const std::vector<std::string>& sets) {
  gransph::Overrides out;
  for (const auto& s : sets) out.push_back(gransph::parse_override(s));
  return out;
}

int print_schema(bool markdown) {
  auto cell = [](std::string t) {  // a '|' inside a cell would end it
    for (std::size_t at = 0; (at = t.find('|', at)) != std::string::npos; at += 2) t.insert(at, "\\");
    return t;
  };
  std::string section;
  for (const auto& k : gransph::schema_documentation()) {
    if (!markdown) {
      std::cout << fmt::format("{}.{}  ({}{})  default: {}  allowed: {}\n    {}\n", k.section, k.key, k.type,
                               k.unit.empty() ? "" : ", " + k.unit, k.default_value, k.allowed, k.doc);
      continue;
    }
    if (k.section != section) {
      section = k.section;
      std::cout << fmt::format("\n### [{}]\n\n| key | type | unit | default | allowed | meaning |\n|---|---|---|---|---|---|\n", section);
    }
    std::cout << fmt::format("| `{}` | {} | {} | {} | {} | {} |\n", k.key, k.type, k.unit, cell(k.default_value),
                             cell(k.allowed), cell(k.doc));
  }
  return 0;
}

int check_case(const Commands& c) {
  const gransph::Case cs = gransph::load_case(c.case_file, parse_overrides(c.sets));
  std::cout << gransph::to_toml(cs);
  // What the model carries in slow steady shear, and the steepest bed a cohesionless layer rests on.
  const auto m = gransph::Material::from_case(cs);
  std::cout << fmt::format("\n# material: {}; flowing friction (slow simple shear) {:.4g} = tan {:.4g} deg; "
                           "arrest angle {:.4g} deg\n", m.name(), m.flowing_friction(), m.arrest_angle(),
                           m.arrest_angle());
  return 0;
}

// After a completed run: its slip surfaces (the analysis library), and its pictures when asked.
int finish_run(const gransph::Case& cs, const gransph::RunResult& r, const Commands& c, bool quiet) {
  if (cs.slip_surfaces) {
    gransph::analysis::SlipOptions so;
    so.out_dir = r.out_dir.string();
    so.threshold = cs.slip_threshold;
    so.quiet = quiet;
    try {
      gransph::analysis::extract_slip_surfaces(so);
    } catch (const std::exception& e) {
      throw std::runtime_error(std::string("the run is complete, but its slip surfaces failed: ") + e.what());
    }
  }
#ifdef GRANSPH_HAVE_RENDER
  if (c.render_after) {
    gransph::render::Options ro;
    ro.out_dir = r.out_dir.string();
    ro.quiet = quiet;
    ro.mp4 = true;
    // A log scale shows the slip surfaces (plastic strain ~0.1–1) under the basal shear (~10)
    // that dominates a linear one.
    ro.log = true;
    return gransph::render::run(ro);
  }
#else
  (void)c;
#endif
  return 0;
}

// `gransph run`; `in_run` is set while the solver runs (an error then may be one rank's).
int run_command(Commands& c, int argc, char** argv, bool& in_run) {
  const Communicator& world = Communicator::world();
  const bool speaks = world.rank() == 0;
  const gransph::Case cs = gransph::load_case(c.case_file, parse_overrides(c.sets));
  gransph::RunOptions& o = c.run_opts;
  if (!c.restart_dir.empty()) {
    if (!c.out_dir.empty() && c.out_dir != c.restart_dir)
      throw gransph::Error("--restart " + c.restart_dir + " and --out " + c.out_dir + " name different folders; give one");
    if (o.overwrite) throw gransph::Error("--restart continues a run and --overwrite replaces it; give one");
    c.out_dir = c.restart_dir;
    o.restart = true;
  }
  if (world.parallel() && cs.setup_kind == gransph::Setup::simple_shear)
    throw gransph::Error(fmt::format("simple shear runs on one rank only (started with {} ranks): run it "
                                     "without mpirun", world.size()));
  const bool quiet = c.quiet || !speaks;
  o.out_dir = c.out_dir;
  o.handle_signals = true;
  if (c.threads > 0) omp_set_num_threads(c.threads);
  o.on_progress = gransph::cli::Progress(quiet);
  o.on_warning = [](const std::string& w) { std::cerr << "gransph: warning: " << w << "\n"; };
  for (int i = 0; i < argc; ++i) o.command_line += (i ? " " : "") + std::string(argv[i]);
  in_run = true;
  const gransph::RunResult r = gransph::run_case(cs, o);
  in_run = false;
  if (!speaks) return r.signal != 0 ? 128 + r.signal : 0;
  if (r.signal != 0) {
    std::cerr << fmt::format("{}: interrupted by {} at t = {:.6g} s after {} frames; checkpoint {}; continue with: "
                             "gransph run {} --restart {}\n",
                             cs.name, r.stop_reason, r.simulated_time, r.frames, r.checkpoint.string(), c.case_file,
                             r.out_dir.string());
    return 128 + r.signal;
  }
  if (!quiet)
    std::cerr << fmt::format("{}: {} ({}), {} frames, {} steps, {:.1f} s wall, {:.3g} particle-steps/s -> {}\n",
                             cs.name, r.status, r.stop_reason, r.frames, r.steps, r.wall_seconds,
                             r.particle_steps_per_second, r.out_dir.string());
  return finish_run(cs, r, c, quiet);
}

int gransph_main(int argc, char** argv) {
  const Communicator& world = Communicator::world();
  const bool speaks = world.rank() == 0;
  bool in_run = false;
  CLI::App app{"gransph: SPH simulation of granular flows (Ikari & Gotoh 2016 elastic–plastic model)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("gransph ") + gransph::git_revision());
  Commands c;
  add_commands(app, c);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; any bad command line 2, as for any other bad input.
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    if (*c.schema) return print_schema(c.markdown);
    if (*c.check) return check_case(c);
    if (*c.run) return run_command(c, argc, argv, in_run);
    if (*c.slip) return gransph::analysis::extract_slip_surfaces(c.slip_opts), 0;
#ifdef GRANSPH_HAVE_RENDER
    if (*c.render) return gransph::render::run(c.render_opts);
    if (*c.report) return gransph::cli::run_report(c.report_opts);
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

// Under mpirun every rank runs the same command (parallel/communicator.hpp); rank 0 speaks.
int main(int argc, char** argv) {
  gransph::Communicator::init(argc, argv);
  const int code = gransph_main(argc, argv);
  gransph::Communicator::finalize();
  return code;
}
