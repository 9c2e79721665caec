#pragma once
// Indexed binary min-heap of one event time per grain (the per-grain earliest event of the
// event-driven engine): O(log N) update of any grain's key, O(1) look at the earliest.
#include <cstdint>
#include <limits>
#include <vector>

namespace granrheo::core {

class EventQueue {
 public:
  static constexpr double never = std::numeric_limits<double>::infinity();

  /// n grains, all with key `never`.
  void reset(std::size_t n) {
    heap_.resize(n);
    slot_.resize(n);
    key_.assign(n, never);
    for (std::size_t k = 0; k < n; ++k) heap_[k] = slot_[k] = static_cast<std::uint32_t>(k);
  }
  std::size_t size() const { return heap_.size(); }
  bool empty() const { return heap_.empty(); }
  std::uint32_t top() const { return heap_[0]; }
  double top_key() const { return key_[heap_[0]]; }
  double key(std::uint32_t i) const { return key_[i]; }

  /// Sets grain i's key [s] and restores the heap order.
  void update(std::uint32_t i, double t) {
    const double old = key_[i];
    key_[i] = t;
    if (t < old) sift_up(slot_[i]);
    else sift_down(slot_[i]);
  }
  /// Subtracts dt from every key (the order is unchanged).
  void shift(double dt) {
    for (double& k : key_) k -= dt;
  }

 private:
  void place(std::uint32_t pos, std::uint32_t grain) {
    heap_[pos] = grain;
    slot_[grain] = pos;
  }
  void sift_up(std::uint32_t pos) {
    const std::uint32_t g = heap_[pos];
    const double t = key_[g];
    while (pos > 0) {
      const std::uint32_t parent = (pos - 1) / 2;
      if (!(t < key_[heap_[parent]])) break;
      place(pos, heap_[parent]);
      pos = parent;
    }
    place(pos, g);
  }
  void sift_down(std::uint32_t pos) {
    const std::uint32_t n = static_cast<std::uint32_t>(heap_.size());
    const std::uint32_t g = heap_[pos];
    const double t = key_[g];
    for (;;) {
      std::uint32_t child = 2 * pos + 1;
      if (child >= n) break;
      if (child + 1 < n && key_[heap_[child + 1]] < key_[heap_[child]]) ++child;
      if (!(key_[heap_[child]] < t)) break;
      place(pos, heap_[child]);
      pos = child;
    }
    place(pos, g);
  }

  std::vector<std::uint32_t> heap_;  // heap order of grains
  std::vector<std::uint32_t> slot_;  // position of each grain in heap_
  std::vector<double> key_;          // [s] each grain's event time
};

}  // namespace granrheo::core
