#pragma once
// Indexed 4-ary min-heap of one event time per grain (the per-grain earliest event of the
// event-driven engine): O(log N) update of any grain's key, O(1) look at the earliest.
// Keys are stored in heap order beside their grain, so a sift step reads one node's four
// children from one or two cache lines: half the levels of a binary heap and no indirection
// (the heap's lower levels miss the cache for large N).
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
    for (std::size_t k = 0; k < n; ++k) {
      heap_[k] = {never, static_cast<std::uint32_t>(k)};
      slot_[k] = static_cast<std::uint32_t>(k);
    }
  }
  std::size_t size() const { return heap_.size(); }
  bool empty() const { return heap_.empty(); }
  std::uint32_t top() const { return heap_[0].grain; }
  double top_key() const { return heap_[0].key; }
  double key(std::uint32_t i) const { return heap_[slot_[i]].key; }
  /// The grain at heap position k (1 to 4: the top's children, the next events but one).
  std::uint32_t at(std::size_t k) const { return heap_[k].grain; }

  /// Sets grain i's key [s] and restores the heap order.
  void update(std::uint32_t i, double t) {
    const std::uint32_t pos = slot_[i];
    const double old = heap_[pos].key;
    if (t < old) sift_up(pos, {t, i});
    else sift_down(pos, {t, i});
  }
  /// Saves or loads the heap (Archive: rheometer/checkpoint_archive.hpp); a load checks that
  /// it is a permutation of n grains in heap order, else throws via bad().
  template <class Archive, class Bad>
  void serialize(Archive& ar, std::size_t n, Bad&& bad) {
    ar("heap", heap_);
    ar("slot", slot_);
    if constexpr (Archive::loading) {
      if (heap_.size() != n || slot_.size() != n) bad();
      for (std::size_t k = 0; k < n; ++k) {
        if (heap_[k].grain >= n || slot_[heap_[k].grain] != k) bad();
        if (k > 0 && heap_[k].key < heap_[(k - 1) / arity].key) bad();
      }
    }
  }
  /// Subtracts dt from every key (the order is unchanged).
  void shift(double dt) {
    for (Node& n : heap_) n.key -= dt;
  }

 private:
  struct Node {
    double key;           // [s]
    std::uint32_t grain;
  };
  static constexpr std::uint32_t arity = 4;

  void place(std::uint32_t pos, const Node& n) {
    heap_[pos] = n;
    slot_[n.grain] = pos;
  }
  void sift_up(std::uint32_t pos, const Node& n) {
    while (pos > 0) {
      const std::uint32_t parent = (pos - 1) / arity;
      if (!(n.key < heap_[parent].key)) break;
      place(pos, heap_[parent]);
      pos = parent;
    }
    place(pos, n);
  }
  void sift_down(std::uint32_t pos, const Node& n) {
    const auto size = static_cast<std::uint32_t>(heap_.size());
    for (;;) {
      const std::uint32_t first = arity * pos + 1;
      if (first >= size) break;
      const std::uint32_t last = first + arity < size ? first + arity : size;
      std::uint32_t least = first;
      for (std::uint32_t c = first + 1; c < last; ++c)
        if (heap_[c].key < heap_[least].key) least = c;
      if (!(heap_[least].key < n.key)) break;
      place(pos, heap_[least]);
      pos = least;
    }
    place(pos, n);
  }

  std::vector<Node> heap_;           // heap order
  std::vector<std::uint32_t> slot_;  // position of each grain in heap_
};

}  // namespace granrheo::core
