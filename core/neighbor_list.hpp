#pragma once
// Verlet half neighbour list (each pair once, j > i, rows sorted by j) in CSR form, built
// from a cell list with a skin, plus per-pair contact history that survives rebuilds,
// periodic wrapping and spatial re-sorting.
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "core/box.hpp"
#include "core/cell_list.hpp"
#include "core/errors.hpp"
#include "core/particles.hpp"

namespace granrheo::core {

/// v.resize(n) with at most 1/32 spare capacity: a plain resize past the capacity doubles it,
/// which for the per-entry arrays of a list that grows by one entry is twice the memory.
template <class V>
void resize_tight(V& v, std::size_t n) {
  if (n > v.capacity()) v.reserve(n + n / 32);
  v.resize(n);
}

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
  /// Saves or loads the list (Archive: rheometer/checkpoint_archive.hpp); a load checks that
  /// it is a well-formed list of n grains.
  template <class Archive>
  void serialize(Archive& ar, std::size_t n) {
    ar("row_start", row_start_);
    ar("neighbour", neighbour_);
    if constexpr (Archive::loading) {
      const auto bad = [] { throw InputError("checkpoint: the neighbour list is malformed (damaged file)"); };
      if (row_start_.size() != n + 1 || row_start_.front() != 0 || row_start_.back() != neighbour_.size()) bad();
      owner_.resize(neighbour_.size());
      for (std::size_t i = 0; i < n; ++i) {
        if (row_start_[i + 1] < row_start_[i]) bad();
        for (std::uint32_t k = row_start_[i]; k < row_start_[i + 1]; ++k) {
          if (neighbour_[k] <= i || neighbour_[k] >= n) bad();
          owner_[k] = static_cast<std::uint32_t>(i);
        }
      }
    }
  }

  std::size_t bytes() const {
    std::size_t b = (row_start_.capacity() + neighbour_.capacity() + owner_.capacity() +
                     bj_.capacity()) * sizeof(std::uint32_t);
    for (const auto& l : local_) b += l.capacity() * sizeof(std::uint32_t);
    for (const auto* v : {&bx_, &by_, &bz_, &br_}) b += v->capacity() * sizeof(double);
    return b;
  }

 private:
  std::vector<std::uint32_t> row_start_, neighbour_, owner_;
  std::vector<std::vector<std::uint32_t>> local_;  // build buffers of threads 1, 2, ...
  // Build scratch: the grains in cell order (position and radius for the SIMD tests, index).
  std::vector<double> bx_, by_, bz_, br_;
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
  /// Per list entry, 1 if the pair touched at the last force evaluation (its history may be
  /// non-zero), kept by the force loop: separations are found from one byte per entry
  /// instead of reading every history.
  std::uint8_t* touching() { return touching_.data(); }
  const std::uint8_t* touching() const { return has_history ? touching_.data() : nullptr; }
  const std::vector<History>& history_values() const { return history_; }
  /// Positions at the last build, as single-precision offsets from the box's lower corner
  /// (12 bytes a grain instead of 24); each is within reference_error() of the true one.
  const std::vector<std::array<float, 3>>& reference_offset() const { return reference_; }
  /// [m] bound on |reference - position at the build| (rounding to float).
  double reference_error() const { return reference_error_; }
  std::size_t builds() const { return builds_; }

  /// Wraps positions, optionally re-sorts grains along the cell order, rebuilds the list and
  /// carries the history of every active contact over to its new slot.
  void rebuild(Particles& p, const Box& box, bool resort);

  /// Saves or loads the list, histories, reference positions and build count of n grains.
  template <class Archive>
  void serialize(Archive& ar, std::size_t n) {
    list_.serialize(ar, n);
    if constexpr (has_history) {
      ar("history", history_);
      ar("touching", touching_);
      if constexpr (Archive::loading)
        if (history_.size() != list_.pairs() || touching_.size() != list_.pairs())
          throw InputError("checkpoint: the contact histories do not match the list (damaged file)");
    }
    ar("reference", reference_);
    ar("reference_error", reference_error_);
    ar("builds", builds_);
    if constexpr (Archive::loading)
      if (reference_.size() != n) throw InputError("checkpoint: the reference positions do not match the grains (damaged file)");
  }

  /// The cell order's block size (CellList::set_block_cells), from the next build on.
  void set_block_cells(int cells) { cells_.set_block_cells(cells); }
  int block_rows() const { return cells_.block_rows(); }

  std::size_t bytes() const {
    std::size_t b = list_.bytes() + cells_.bytes() + history_.capacity() * sizeof(History) + touching_.capacity() +
                    reference_.capacity() * sizeof(std::array<float, 3>);
    for (const auto& a : active_) b += a.capacity() * sizeof(ActiveContact);
    return b;
  }

 private:
  double skin_;
  PairList list_;
  CellList cells_;
  std::vector<History> history_;
  std::vector<std::uint8_t> touching_;
  std::vector<std::array<float, 3>> reference_;
  double reference_error_ = 0.0;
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
    for (std::size_t i = block(t); i < block(t + 1); ++i) box.wrap(p.position[i], p.image[i], &p.velocity[i]);
    // Active contacts of the thread's rows, keyed by grain index before any re-sort; counted
    // first so that the list is held at its exact size.
    auto& mine = active_[static_cast<std::size_t>(t)];
    mine.clear();
    if constexpr (has_history) {
      const auto& start = list_.row_start();
      const auto& nbr = list_.neighbour();
      if (start.size() == n + 1) {
        std::size_t count = 0;
        for (std::uint32_t k = start[block(t)]; k < start[block(t + 1)]; ++k) count += touching_[k];
        if (count > mine.capacity()) mine.reserve(count + count / 16);
        for (std::size_t i = block(t); i < block(t + 1); ++i)
          for (std::uint32_t k = start[i]; k < start[i + 1]; ++k)
            if (touching_[k] && history_[k].active())
              mine.push_back({static_cast<std::uint32_t>(i), nbr[k], history_[k]});
      }
    }
  }

  // After a re-sort a contact's new row may belong to another thread's block: then every
  // thread scans all lists for the rows of its own block.
  bool rows_moved = false;
  if (resort) {
    double rmax = 0.0;
    for (double r : p.radius) rmax = std::max(rmax, r);
    cells_.build(p.position, box, 2.0 * rmax + skin_);
    const std::vector<std::uint32_t>& order = cells_.sorted();
    p.permute(order);
    if constexpr (has_history) {
      std::vector<std::uint32_t> new_index(order.size());
      for (std::uint32_t k = 0; k < order.size(); ++k) new_index[order[k]] = k;
#pragma omp parallel for schedule(static, 1) num_threads(nthreads)
      for (int s = 0; s < nthreads; ++s)
        for (ActiveContact& a : active_[static_cast<std::size_t>(s)]) {
          a.i = new_index[a.i];
          a.j = new_index[a.j];
          if (a.i > a.j) {  // the pair changed row: the history is seen from the other grain
            std::swap(a.i, a.j);
            a.history = a.history.swapped();
          }
        }
      rows_moved = nthreads > 1;
    }
  }

  list_.build(p, box, skin_, cells_);
  if constexpr (has_history) resize_tight(history_, list_.pairs()), resize_tight(touching_, list_.pairs());
  resize_tight(reference_, n);
  double largest_offset = 0.0;
#pragma omp parallel num_threads(nthreads) reduction(max : largest_offset)
  {
    const int t = omp_get_thread_num();
    for (std::size_t i = block(t); i < block(t + 1); ++i)
      for (int a = 0; a < 3; ++a) {
        const double offset = p.position[i][a] - box.lo()[a];
        reference_[i][static_cast<std::size_t>(a)] = static_cast<float>(offset);
        largest_offset = std::max(largest_offset, std::abs(offset));
      }
    if constexpr (has_history) {
      const auto& start = list_.row_start();
      std::fill(history_.begin() + start[block(t)], history_.begin() + start[block(t + 1)], History{});
      std::fill(touching_.begin() + start[block(t)], touching_.begin() + start[block(t + 1)], std::uint8_t{0});
      const std::uint32_t first = static_cast<std::uint32_t>(block(t)), last = static_cast<std::uint32_t>(block(t + 1));
      for (int s = rows_moved ? 0 : t; s < (rows_moved ? nthreads : t + 1); ++s)
        for (const ActiveContact& a : active_[static_cast<std::size_t>(s)]) {
          if (a.i < first || a.i >= last) continue;
          const std::int64_t k = list_.find(a.i, a.j);
          if (k >= 0) history_[static_cast<std::size_t>(k)] = a.history, touching_[static_cast<std::size_t>(k)] = 1;
        }
    }
  }
  // Rounding to float moves each component by at most 2^-24 of its size: 2^-23 of the
  // largest bounds the length of the error vector (sqrt(3) 2^-24) with room to spare.
  reference_error_ = largest_offset * 0x1p-23;
  ++builds_;
}

}  // namespace granrheo::core
