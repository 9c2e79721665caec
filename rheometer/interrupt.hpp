#pragma once
// A SIGINT or SIGTERM asks a running simulation to stop after its current step: the handler
// only stores the signal number, and the run polls it between steps (then writes a checkpoint
// and an interrupted result). A second signal ends the process at once.
namespace granrheo::rheometer {

/// Installs the handlers for SIGINT and SIGTERM and forgets an earlier stop request.
void install_interrupt_handlers();
/// Catches `signo` as a stop request that may come any number of times and never ends the
/// process by itself. For the notice of a parent's death (PR_SET_PDEATHSIG), which Linux sends
/// again each time the child passes from one dying thread of its parent to the next.
void catch_repeatable_stop(int signo);
/// The signal that asked the run to stop, 0 if none.
int interrupt_signal();
/// Asks the run to stop as if `signo` had come (e.g. a Python progress callback that raised).
void request_stop(int signo);

}  // namespace granrheo::rheometer
