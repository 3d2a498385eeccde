#include "solver/interrupts.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstring>

#include <fmt/format.h>

namespace gransph {

namespace {

volatile std::sig_atomic_t g_signal = 0;
volatile std::sig_atomic_t g_speaks = 1;

// The kept note, double-buffered: set_kept_note fills the buffer not in use, then publishes it by
// its index; a handler reads whichever is published (an int store is atomic for a signal handler).
constexpr std::size_t note_capacity = 1024;
char g_note[2][note_capacity];
std::size_t g_note_length[2] = {0, 0};
volatile std::sig_atomic_t g_note_index = 0;

void say(const char* text, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(2, text, n);
    if (w <= 0) return;
    text += w, n -= static_cast<std::size_t>(w);
  }
}

// "<message>[; <note>]\n" on stderr, from a handler.
void say_with_note(const char* message, std::size_t n) {
  say(message, n);
  const int k = g_note_index;
  if (g_note_length[k] > 0) say("; ", 2), say(g_note[k], g_note_length[k]);
  say("\n", 1);
}

extern "C" void on_stop_signal(int sig) {
  if (g_signal != 0) {
    const char msg[] = "\ngransph: second signal: exiting now; every finished frame is intact, restart from the last "
                       "checkpoint with --restart";
    if (g_speaks) say_with_note(msg, sizeof msg - 1);
    ::_exit(128 + sig);
  }
  g_signal = sig;
  const char msg[] = "\ngransph: interrupted: finishing the current step, writing the frames due and a checkpoint "
                     "(signal again to exit at once)";
  if (g_speaks) say_with_note(msg, sizeof msg - 1);
}

}  // namespace

Interrupts::Interrupts(bool handle_signals, long interrupt_after_steps, bool speaks)
    : enabled_(handle_signals), interrupt_after_steps_(interrupt_after_steps) {
  g_signal = 0;
  g_speaks = speaks;
  set_kept_note("");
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

void Interrupts::set_kept_note(const std::string& note) {
  const int k = 1 - g_note_index;
  g_note_length[k] = std::min(note.size(), note_capacity);
  std::memcpy(g_note[k], note.data(), g_note_length[k]);
  g_note_index = k;
}

std::string signal_name(int sig) {
  return sig == SIGTERM ? "SIGTERM" : sig == SIGINT ? "SIGINT" : fmt::format("signal {}", sig);
}

}  // namespace gransph
