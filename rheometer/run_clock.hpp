#pragma once
// Where a run may stop or save itself (docs/reliability.md): an engine polls the clock before
// every step (or, if it does not step, before every sampling window). A signal stops the run
// there, after a checkpoint; a periodic checkpoint is written when its wall-time interval has
// passed. Between two polls the engine's state is complete, so a checkpoint taken at a poll
// continues bit for bit.
#include <functional>
#include <string>

#include "rheometer/interrupt.hpp"

namespace granrheo::rheometer {

class RunClock {
 public:
  /// Thrown by a poll when a SIGINT or SIGTERM asked the run to stop.
  struct Interrupted {};

  /// `write(required)` writes a checkpoint (a required one must succeed); `wall()` is the
  /// run's wall time [s]. No path: no checkpoints, a signal still stops the run.
  RunClock(std::string path, double interval_seconds, std::function<void(bool required)> write,
           std::function<double()> wall)
      : path_(std::move(path)), interval_(interval_seconds), write_(std::move(write)), wall_(std::move(wall)),
        next_(interval_seconds) {}

  /// Before a step: the wall clock is read every 32 polls.
  void poll() {
    if (interrupt_signal() != 0) stop();
    if (path_.empty() || interval_ <= 0.0 || ++polls_since_read_ < 32) return;
    polls_since_read_ = 0;
    periodic();
  }
  /// Before a window of an engine that polls once per window: the wall clock is read each time.
  void poll_window() {
    if (interrupt_signal() != 0) stop();
    if (path_.empty() || interval_ <= 0.0) return;
    periodic();
  }

  /// Resets the next periodic checkpoint to one interval from the start of this session.
  void restart() { next_ = interval_; }

 private:
  [[noreturn]] void stop() {
    if (!path_.empty()) write_(true);
    throw Interrupted{};
  }
  void periodic() {
    if (wall_() < next_) return;
    write_(false);
    next_ = wall_() + interval_;
  }

  std::string path_;
  double interval_;
  std::function<void(bool)> write_;
  std::function<double()> wall_;
  double next_;  // [s] wall time of the next periodic checkpoint
  unsigned polls_since_read_ = 0;
};

}  // namespace granrheo::rheometer
