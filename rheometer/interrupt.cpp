#include "rheometer/interrupt.hpp"

#include <csignal>

namespace granrheo::rheometer {

namespace {

volatile std::sig_atomic_t g_signal = 0;

extern "C" void note_signal(int signo) {
  if (g_signal == 0) g_signal = signo;
  std::signal(signo, SIG_DFL);  // the next one is not caught
}

extern "C" void note_repeatable_signal(int signo) {
  if (g_signal == 0) g_signal = signo;
}

}  // namespace

void install_interrupt_handlers() {
  g_signal = 0;  // a stop request of an earlier run (the Python API runs several in one process)
  std::signal(SIGINT, note_signal);
  std::signal(SIGTERM, note_signal);
}

void catch_repeatable_stop(int signo) {
  struct sigaction sa {};
  sa.sa_handler = note_repeatable_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(signo, &sa, nullptr);
}

int interrupt_signal() { return g_signal; }

void request_stop(int signo) {
  if (g_signal == 0) g_signal = signo;
}

}  // namespace granrheo::rheometer
