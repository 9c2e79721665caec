#pragma once
// Verlet half neighbour list (each pair once, j > i, rows sorted by j) in CSR form, built
// from a cell list with a skin, plus per-pair contact history that survives rebuilds,
// periodic wrapping and spatial re-sorting.
#include <algorithm>
#include <cstdint>
#include <tuple>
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
    return list_.bytes() + cells_.bytes() + history_.capacity() * sizeof(History) +
           reference_.capacity() * sizeof(Vec3);
  }

 private:
  double skin_;
  PairList list_;
  CellList cells_;
  std::vector<History> history_;
  std::vector<Vec3> reference_;
  std::size_t builds_ = 0;
};

template <class History>
void NeighborList<History>::rebuild(Particles& p, const Box& box, bool resort) {
  for (std::size_t i = 0; i < p.size(); ++i) box.wrap(p.position[i], p.image[i]);

  // Active contacts, keyed by grain index before any re-sort.
  std::vector<std::tuple<std::uint32_t, std::uint32_t, History>> active;
  if constexpr (has_history) {
    const auto& start = list_.row_start();
    const auto& nbr = list_.neighbour();
    for (std::uint32_t i = 0; i + 1 < start.size(); ++i)
      for (std::uint32_t k = start[i]; k < start[i + 1]; ++k)
        if (history_[k].active()) active.emplace_back(i, nbr[k], history_[k]);
  }

  if (resort) {
    double rmax = 0.0;
    for (double r : p.radius) rmax = std::max(rmax, r);
    cells_.build(p.position, box, 2.0 * rmax + skin_);
    const std::vector<std::uint32_t> order = cells_.sorted();
    p.permute(order);
    if constexpr (has_history) {
      std::vector<std::uint32_t> new_index(order.size());
      for (std::uint32_t k = 0; k < order.size(); ++k) new_index[order[k]] = k;
      for (auto& [i, j, h] : active) {
        i = new_index[i];
        j = new_index[j];
        if (i > j) {  // the pair changed row: the history is seen from the other grain
          std::swap(i, j);
          h = h.swapped();
        }
      }
      std::sort(active.begin(), active.end(), [](const auto& a, const auto& b) {
        return std::tie(std::get<0>(a), std::get<1>(a)) < std::tie(std::get<0>(b), std::get<1>(b));
      });
    }
  }

  list_.build(p, box, skin_, cells_);
  if constexpr (has_history) {
    history_.assign(list_.pairs(), History{});
    for (const auto& [i, j, h] : active) {
      const std::int64_t k = list_.find(i, j);
      if (k >= 0) history_[static_cast<std::size_t>(k)] = h;
    }
  }
  reference_ = p.position;
  ++builds_;
}

}  // namespace granrheo::core
