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
/// (row-major index: x fastest, then y, z; periodic axes wrap; not CellList's blocked order);
/// returns their count.
int adjacent_cells(const std::array<int, 3>& dims, const Box& box, int c, std::array<int, 27>& out);

/// The cells' order: x fastest within a row of cells along x, the rows (y, z) in blocks of
/// whole y-rows, each block's rows in z-major order. A block holds at most block_cells cells
/// (default_block_cells) of the xy plane, so that the rows a z-neighbour away lie within a
/// block's plane of each other in memory, not a whole plane: with row-major order at 1e6
/// grains they were ~13,000 grains apart, beyond the caches (docs/numerics.md, "Scaling").
/// A plane of at most block_cells cells is one block: the row-major order.
class CellList {
 public:
  static constexpr int default_block_cells = 1024;

  /// Bins positions into cells of edge >= min_cell_size [m].
  void build(const std::vector<Vec3>& position, const Box& box, double min_cell_size);
  /// The largest block of the xy plane, in cells (>= 1; tests use small ones).
  void set_block_cells(int cells) { block_cells_ = std::max(1, cells); }

  const std::array<int, 3>& dims() const { return dims_; }
  /// Rows (y, z) per block (the last one may hold fewer): dims()[1] when not blocked.
  int block_rows() const { return block_rows_; }
  int cell_of(const Vec3& x) const;
  /// Grains of cell c are sorted_[start_[c] .. start_[c+1]).
  const std::vector<std::uint32_t>& start() const { return start_; }
  const std::vector<std::uint32_t>& sorted() const { return sorted_; }
  /// The cells adjacent to (and including) cell c (adjacent_cells) as ranges [begin, end) of
  /// positions in sorted(): for each (y, z) row, the cells x-1 .. x+1 are contiguous there
  /// except across the periodic wrap; returns the count.
  int neighbour_runs(int c, std::array<std::array<std::uint32_t, 2>, 18>& out) const;
  std::size_t bytes() const {
    return (start_.capacity() + sorted_.capacity() + cell_.capacity() + row_of_.capacity() + y_of_row_.capacity() +
            z_of_row_.capacity()) *
           sizeof(std::uint32_t);
  }

 private:
  int row(int y, int z) const { return static_cast<int>(row_of_[static_cast<std::size_t>(z * dims_[1] + y)]); }
  void order_rows();

  Box box_;
  int block_cells_ = default_block_cells;
  int block_rows_ = 1;
  std::vector<std::uint32_t> row_of_, y_of_row_, z_of_row_;  // (y, z) -> row and back
  std::array<int, 3> dims_{1, 1, 1};
  Vec3 inv_size_{};
  std::vector<std::uint32_t> start_, sorted_, cell_;
};

}  // namespace granrheo::core
