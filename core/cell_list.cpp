#include "core/cell_list.hpp"

#include <algorithm>
#include <cmath>

namespace granrheo::core {

void CellList::build(const std::vector<Vec3>& position, const Box& box, double min_cell_size) {
  box_ = box;
  for (int k = 0; k < 3; ++k) {
    dims_[k] = std::max(1, static_cast<int>(std::floor(box.length(k) / min_cell_size)));
    dims_[k] = std::min(dims_[k], 1024);  // bounds the cell count for dilute boxes
    inv_size_[k] = dims_[k] / box.length(k);
  }
  order_rows();
  const std::size_t ncell = static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2];
  const std::size_t n = position.size();
  cell_.resize(n);
  start_.assign(ncell + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    cell_[i] = static_cast<std::uint32_t>(cell_of(position[i]));
    ++start_[cell_[i] + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) start_[c + 1] += start_[c];
  sorted_.resize(n);
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) sorted_[fill[cell_[i]]++] = static_cast<std::uint32_t>(i);
}

// Blocks of whole y-rows, as even as the block size allows; within a block z-major, so that
// the rows about a cell are at most block_rows_ + 1 rows apart except across a block's edge.
void CellList::order_rows() {
  const int nx = dims_[0], ny = dims_[1], nz = dims_[2];
  const int blocks = std::clamp((nx * ny + block_cells_ - 1) / block_cells_, 1, ny);
  block_rows_ = (ny + blocks - 1) / blocks;
  const std::size_t rows = static_cast<std::size_t>(ny) * nz;
  row_of_.resize(rows);
  y_of_row_.resize(rows);
  z_of_row_.resize(rows);
  std::uint32_t r = 0;
  for (int y0 = 0; y0 < ny; y0 += block_rows_)
    for (int z = 0; z < nz; ++z)
      for (int y = y0; y < std::min(ny, y0 + block_rows_); ++y, ++r) {
        row_of_[static_cast<std::size_t>(z * ny + y)] = r;
        y_of_row_[r] = static_cast<std::uint32_t>(y);
        z_of_row_[r] = static_cast<std::uint32_t>(z);
      }
}

int CellList::cell_of(const Vec3& x) const {
  int c[3];
  for (int k = 0; k < 3; ++k) {
    c[k] = static_cast<int>(std::floor((x[k] - box_.lo()[k]) * inv_size_[k]));
    c[k] = std::clamp(c[k], 0, dims_[k] - 1);  // non-periodic axes: grains beyond the faces
  }
  return row(c[1], c[2]) * dims_[0] + c[0];
}

namespace {

// Distinct coordinates centre - 1 .. centre + 1 along an axis of `count` cells (wrapped on a
// periodic axis, clipped on an open one); returns how many.
int axis_neighbours(int centre, int count, bool periodic, int* values) {
  int m = 0;
  for (int o = -1; o <= 1; ++o) {
    int v = centre + o;
    if (periodic) v = (v + count) % count;
    else if (v < 0 || v >= count) continue;
    if (std::find(values, values + m, v) == values + m) values[m++] = v;
  }
  return m;
}

}  // namespace

int adjacent_cells(const std::array<int, 3>& dims, const Box& box, int c, std::array<int, 27>& out) {
  const int centre[3] = {c % dims[0], (c / dims[0]) % dims[1], c / (dims[0] * dims[1])};
  int values[3][3], counts[3];
  for (int k = 0; k < 3; ++k) counts[k] = axis_neighbours(centre[k], dims[k], box.periodic(k), values[k]);
  int m = 0;
  for (int a = 0; a < counts[2]; ++a)
    for (int b = 0; b < counts[1]; ++b)
      for (int d = 0; d < counts[0]; ++d)
        out[m++] = (values[2][a] * dims[1] + values[1][b]) * dims[0] + values[0][d];
  return m;
}

int CellList::neighbour_runs(int c, std::array<std::array<std::uint32_t, 2>, 18>& out) const {
  const int nx = dims_[0], cx = c % nx;
  const int cy = static_cast<int>(y_of_row_[static_cast<std::size_t>(c / nx)]);
  const int cz = static_cast<int>(z_of_row_[static_cast<std::size_t>(c / nx)]);
  // Distinct rows (y, z) about the cell.
  int ys[3], zs[3];
  const int ny = axis_neighbours(cy, dims_[1], box_.periodic(1), ys);
  const int nz = axis_neighbours(cz, dims_[2], box_.periodic(2), zs);
  // Cells x-1 .. x+1 of a row as ranges of x cells [lo, hi).
  int ranges[2][2], nranges = 0;
  if (nx <= 2) {
    ranges[nranges][0] = 0, ranges[nranges++][1] = nx;
  } else {
    const int lo = cx - 1, hi = cx + 2;
    if (lo >= 0 && hi <= nx) {
      ranges[nranges][0] = lo, ranges[nranges++][1] = hi;
    } else if (lo < 0) {
      ranges[nranges][0] = 0, ranges[nranges++][1] = hi;
      if (box_.periodic(0)) ranges[nranges][0] = nx - 1, ranges[nranges++][1] = nx;
    } else {
      ranges[nranges][0] = lo, ranges[nranges++][1] = nx;
      if (box_.periodic(0)) ranges[nranges][0] = 0, ranges[nranges++][1] = 1;
    }
  }
  int m = 0;
  for (int a = 0; a < nz; ++a) {
    // With Lees-Edwards images a row across the z faces is shifted by the offset along x:
    // take all of it (the minimum image then finds the pairs).
    const bool across = box_.sheared() && std::abs(zs[a] - cz) > 1;
    const bool two_layers = box_.sheared() && dims_[2] <= 2;
    for (int b = 0; b < ny; ++b) {
      const int row = this->row(ys[b], zs[a]) * nx;
      if (across || two_layers) {
        const std::uint32_t begin = start_[static_cast<std::size_t>(row)], end = start_[static_cast<std::size_t>(row + nx)];
        if (end > begin) out[static_cast<std::size_t>(m++)] = {begin, end};
        continue;
      }
      for (int r = 0; r < nranges; ++r) {
        const std::uint32_t begin = start_[static_cast<std::size_t>(row + ranges[r][0])];
        const std::uint32_t end = start_[static_cast<std::size_t>(row + ranges[r][1])];
        if (end > begin) out[static_cast<std::size_t>(m++)] = {begin, end};
      }
    }
  }
  return m;
}

}  // namespace granrheo::core
