#pragma once
// Verlet half neighbour list (each pair once, j > i, rows sorted by j) in CSR form, built
// from a cell list with a skin, plus per-pair contact history that survives rebuilds,
// periodic wrapping and spatial re-sorting.
#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "core/box.hpp"
#include "core/cell_list.hpp"
#include "core/particles.hpp"

namespace granrheo::core {

/// History of a contact law without memory (frictionless): an empty type, never stored.
struct NoHistory {};

/// Pairs (i, j) with |x_i - x_j| < R_i + R_j + skin, excluding frozen-frozen pairs.
class PairList {
 public:
  void build(const Particles& p, const Box& box, double skin, CellList& cells);

  std::size_t pairs() const { return neighbour_.size(); }
  const std::vector<std::uint32_t>& row_start() const { return row_start_; }
  const std::vector<std::uint32_t>& neighbour() const { return neighbour_; }
  /// Row (grain i) of each entry, for loops over entries rather than rows.
  const std::vector<std::uint32_t>& owner() const { return owner_; }
  /// Index of pair (i, j), i < j, in neighbour(); -1 if absent.
  std::int64_t find(std::uint32_t i, std::uint32_t j) const;
  std::size_t bytes() const {
    std::size_t b = (row_start_.capacity() + neighbour_.capacity() + owner_.capacity() +
                     bj_.capacity()) * sizeof(std::uint32_t);
    for (const auto& l : local_) b += l.capacity() * sizeof(std::uint32_t);
    for (const auto* v : {&bx_, &by_, &bz_, &br_, &bi_, &bfree_}) b += v->capacity() * sizeof(double);
    return b;
  }

 private:
  std::vector<std::uint32_t> row_start_, neighbour_, owner_;
  std::vector<std::vector<std::uint32_t>> local_;  // per-thread build buffers
  // Build scratch: the grains in cell order (position, radius, index and 1 if free, as doubles
  // for the SIMD tests; bj_ the index as an entry).
  std::vector<double> bx_, by_, bz_, br_, bi_, bfree_;
  std::vector<std::uint32_t> bj_;
};

template <class History>
class NeighborList {
 public:
  static constexpr bool has_history = !std::is_empty_v<History>;

  explicit NeighborList(double skin = 0.0) : skin_(skin) {}

  double skin() const { return skin_; }
  const PairList& pairs() const { return list_; }
  History* history() { return history_.data(); }
  const std::vector<History>& history_values() const { return history_; }
  const std::vector<Vec3>& reference_position() const { return reference_; }
  std::size_t builds() const { return builds_; }

  /// Wraps positions, optionally re-sorts grains along the cell order, rebuilds the list and
  /// carries the history of every active contact over to its new slot.
  void rebuild(Particles& p, const Box& box, bool resort);

  std::size_t bytes() const {
    std::size_t b = list_.bytes() + cells_.bytes() + history_.capacity() * sizeof(History) +
                    reference_.capacity() * sizeof(Vec3);
    for (const auto& a : active_) b += a.capacity() * sizeof(ActiveContact);
    return b;
  }

 private:
  double skin_;
  PairList list_;
  CellList cells_;
  std::vector<History> history_;
  std::vector<Vec3> reference_;
  struct ActiveContact {
    std::uint32_t i, j;
    History history;
  };
  std::vector<std::vector<ActiveContact>> active_;  // per thread, reused between rebuilds
  std::size_t builds_ = 0;
};

template <class History>
void NeighborList<History>::rebuild(Particles& p, const Box& box, bool resort) {
  const std::size_t n = p.size();
  const int nthreads = omp_get_max_threads();
  // Rows of thread t: [n t / T, n (t+1) / T), here and in PairList::build.
  auto block = [&](int t) { return n * static_cast<std::size_t>(t) / static_cast<std::size_t>(nthreads); };
  active_.resize(static_cast<std::size_t>(nthreads));
#pragma omp parallel num_threads(nthreads)
  {
    const int t = omp_get_thread_num();
    for (std::size_t i = block(t); i < block(t + 1); ++i) box.wrap(p.position[i], p.image[i]);
    // Active contacts of the thread's rows, keyed by grain index before any re-sort.
    auto& mine = active_[static_cast<std::size_t>(t)];
    mine.clear();
    if constexpr (has_history) {
      const auto& start = list_.row_start();
      const auto& nbr = list_.neighbour();
      if (start.size() == n + 1)
        for (std::size_t i = block(t); i < block(t + 1); ++i)
          for (std::uint32_t k = start[i]; k < start[i + 1]; ++k)
            if (history_[k].active()) mine.push_back({static_cast<std::uint32_t>(i), nbr[k], history_[k]});
    }
  }

  if (resort) {
    double rmax = 0.0;
    for (double r : p.radius) rmax = std::max(rmax, r);
    cells_.build(p.position, box, 2.0 * rmax + skin_);
    const std::vector<std::uint32_t> order = cells_.sorted();
    p.permute(order);
    if constexpr (has_history) {
      // Pairs change rows: gather them, renumber, and hand each to the thread of its new row.
      std::vector<ActiveContact> all;
      for (auto& mine : active_) all.insert(all.end(), mine.begin(), mine.end()), mine.clear();
      std::vector<std::uint32_t> new_index(order.size());
      for (std::uint32_t k = 0; k < order.size(); ++k) new_index[order[k]] = k;
      for (auto& a : all) {
        a.i = new_index[a.i];
        a.j = new_index[a.j];
        if (a.i > a.j) {  // the pair changed row: the history is seen from the other grain
          std::swap(a.i, a.j);
          a.history = a.history.swapped();
        }
        int t = static_cast<int>(static_cast<std::size_t>(a.i) * static_cast<std::size_t>(nthreads) / n);
        while (t + 1 < nthreads && a.i >= block(t + 1)) ++t;
        while (t > 0 && a.i < block(t)) --t;
        active_[static_cast<std::size_t>(t)].push_back(a);
      }
    }
  }

  list_.build(p, box, skin_, cells_);
  if constexpr (has_history) history_.resize(list_.pairs());
  reference_.resize(n);
#pragma omp parallel num_threads(nthreads)
  {
    const int t = omp_get_thread_num();
    std::copy(p.position.begin() + static_cast<std::ptrdiff_t>(block(t)),
              p.position.begin() + static_cast<std::ptrdiff_t>(block(t + 1)),
              reference_.begin() + static_cast<std::ptrdiff_t>(block(t)));
    if constexpr (has_history) {
      const auto& start = list_.row_start();
      std::fill(history_.begin() + start[block(t)], history_.begin() + start[block(t + 1)], History{});
      for (const ActiveContact& a : active_[static_cast<std::size_t>(t)]) {
        const std::int64_t k = list_.find(a.i, a.j);
        if (k >= 0) history_[static_cast<std::size_t>(k)] = a.history;
      }
    }
  }
  ++builds_;
}

}  // namespace granrheo::core
