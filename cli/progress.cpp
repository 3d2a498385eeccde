#include "progress.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <unistd.h>

namespace gransph::cli {

Progress::Progress(bool quiet) : quiet_(quiet), tty_(::isatty(2)) {}

void Progress::operator()(const RunProgress& p) {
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

}  // namespace gransph::cli
