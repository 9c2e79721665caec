#pragma once
// Uniform cell binning of grains; used to build neighbour lists and to re-sort grains so
// that neighbours in space are neighbours in memory.
#include <array>
#include <cstdint>
#include <vector>

#include "core/box.hpp"
#include "core/vec3.hpp"

namespace granrheo::core {

/// Distinct cells adjacent to (and including) cell c of a grid of dims cells filling box
/// (x fastest, then y, z; periodic axes wrap); returns their count.
int adjacent_cells(const std::array<int, 3>& dims, const Box& box, int c, std::array<int, 27>& out);

class CellList {
 public:
  /// Bins positions into cells of edge >= min_cell_size [m].
  void build(const std::vector<Vec3>& position, const Box& box, double min_cell_size);

  const std::array<int, 3>& dims() const { return dims_; }
  int cell_of(const Vec3& x) const;
  /// Grains of cell c are sorted_[start_[c] .. start_[c+1]).
  const std::vector<std::uint32_t>& start() const { return start_; }
  const std::vector<std::uint32_t>& sorted() const { return sorted_; }
  /// The cells adjacent to (and including) cell c (adjacent_cells) as ranges [begin, end) of
  /// positions in sorted(): for each (y, z) row, the cells x-1 .. x+1 are contiguous there
  /// except across the periodic wrap; returns the count.
  int neighbour_runs(int c, std::array<std::array<std::uint32_t, 2>, 18>& out) const;
  std::size_t bytes() const {
    return (start_.capacity() + sorted_.capacity() + cell_.capacity()) * sizeof(std::uint32_t);
  }

 private:
  Box box_;
  std::array<int, 3> dims_{1, 1, 1};
  Vec3 inv_size_{};
  std::vector<std::uint32_t> start_, sorted_, cell_;
};

}  // namespace granrheo::core
