#include "solver/interrupts.hpp"

#include <unistd.h>

#include <fmt/format.h>

namespace gransph {

namespace {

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

}  // namespace

Interrupts::Interrupts(bool handle_signals, long interrupt_after_steps)
    : enabled_(handle_signals), interrupt_after_steps_(interrupt_after_steps) {
  g_signal = 0;
  if (!enabled_) return;
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  ::sigaction(SIGINT, &sa, &old_int_);
  ::sigaction(SIGTERM, &sa, &old_term_);
}

Interrupts::~Interrupts() {
  if (!enabled_) return;
  ::sigaction(SIGINT, &old_int_, nullptr);
  ::sigaction(SIGTERM, &old_term_, nullptr);
}

int Interrupts::requested(long steps) const {
  if (g_signal != 0) return static_cast<int>(g_signal);
  return interrupt_after_steps_ > 0 && steps >= interrupt_after_steps_ ? SIGINT : 0;
}

std::string signal_name(int sig) {
  return sig == SIGTERM ? "SIGTERM" : sig == SIGINT ? "SIGINT" : fmt::format("signal {}", sig);
}

}  // namespace gransph
