#pragma once
// Interrupts: while a run lasts (opt-in, RunOptions::handle_signals), the first SIGINT/SIGTERM
// asks the time loop to stop cleanly at the end of the step; a second one exits at once. Both
// handlers say so on stderr (with ::write, the one output a signal handler may make), followed by
// the run's note of what is kept so far (set_kept_note), so that a run which never reaches the end
// of its step — under mpirun, a rank killed: the launcher then sends SIGTERM to the others, which
// wait for it in a collective call, and SIGKILL a second later — still names its last good frame
// and checkpoint. On several ranks only rank 0 speaks (`speaks`): one message, not one per rank.
#include <csignal>
#include <string>

namespace gransph {

class Interrupts {
 public:
  // Installs the handlers when `handle_signals` (restored on destruction). For tests,
  // `interrupt_after_steps` > 0 behaves as if SIGINT arrived once the solver has made that many steps.
  Interrupts(bool handle_signals, long interrupt_after_steps, bool speaks = true);
  ~Interrupts();
  Interrupts(const Interrupts&) = delete;
  Interrupts& operator=(const Interrupts&) = delete;

  // The signal that asks the run to stop after `steps` steps (0: none).
  int requested(long steps) const;
  // What the handlers add to their message, e.g. "kept: the last good frame … and the checkpoint …"
  // (cut at 1 kB). Not from a signal handler; safe against one arriving meanwhile.
  static void set_kept_note(const std::string& note);

 private:
  bool enabled_;
  long interrupt_after_steps_;
  struct sigaction old_int_ {}, old_term_ {};
};

// The stop reason of an interrupted run: "SIGINT", "SIGTERM" or "signal N".
std::string signal_name(int sig);

}  // namespace gransph
