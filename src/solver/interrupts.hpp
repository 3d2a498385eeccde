#pragma once
// Interrupts: while a run lasts (opt-in, RunOptions::handle_signals), the first SIGINT/SIGTERM
// asks the time loop to stop cleanly at the end of the step; a second one exits at once. Both
// handlers say so on stderr (with ::write, the one output a signal handler may make).
#include <csignal>
#include <string>

namespace gransph {

class Interrupts {
 public:
  // Installs the handlers when `handle_signals` (restored on destruction). For tests,
  // `interrupt_after_steps` > 0 behaves as if SIGINT arrived once the solver has made that many steps.
  Interrupts(bool handle_signals, long interrupt_after_steps);
  ~Interrupts();
  Interrupts(const Interrupts&) = delete;
  Interrupts& operator=(const Interrupts&) = delete;

  // The signal that asks the run to stop after `steps` steps (0: none).
  int requested(long steps) const;

 private:
  bool enabled_;
  long interrupt_after_steps_;
  struct sigaction old_int_ {}, old_term_ {};
};

// The stop reason of an interrupted run: "SIGINT", "SIGTERM" or "signal N".
std::string signal_name(int sig);

}  // namespace gransph
