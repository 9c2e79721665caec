#include "rheometer/interrupt.hpp"

#include <csignal>

namespace granrheo::rheometer {

namespace {

volatile std::sig_atomic_t g_signal = 0;

extern "C" void note_signal(int signo) {
  g_signal = signo;
  std::signal(signo, SIG_DFL);  // the next one is not caught
}

}  // namespace

void install_interrupt_handlers() {
  std::signal(SIGINT, note_signal);
  std::signal(SIGTERM, note_signal);
}

int interrupt_signal() { return g_signal; }

}  // namespace granrheo::rheometer
