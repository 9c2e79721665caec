#include "core/neighbor_list.hpp"

#include <omp.h>

#include <sstream>

#include "core/errors.hpp"

namespace granrheo::core {

void PairList::build(const Particles& p, const Box& box, double skin, CellList& cells) {
  const std::size_t n = p.size();
  double rmax = 0.0;
  for (double r : p.radius) rmax = std::max(rmax, r);
  const double cutoff = 2.0 * rmax + skin;
  for (int k = 0; k < 3; ++k) {
    if (box.periodic(k) && box.length(k) <= 2.0 * cutoff) {
      std::ostringstream msg;
      msg << "periodic box length along " << "xyz"[k] << " = " << box.length(k)
          << " m is too small: it must exceed twice the neighbour cutoff 2*(2*R_max + skin) = "
          << 2.0 * cutoff << " m";
      throw InputError(msg.str());
    }
  }
  cells.build(p.position, box, cutoff);

  row_start_.assign(n + 1, 0);
  const auto& start = cells.start();
  const auto& sorted = cells.sorted();
  // One pass: each thread fills the rows of its contiguous block into a local buffer, then
  // the buffers are concatenated in order.
  const int nthreads = omp_get_max_threads();
  local_.resize(static_cast<std::size_t>(nthreads));
#pragma omp parallel num_threads(nthreads)
  {
    const int t = omp_get_thread_num();
    const std::size_t first = n * t / nthreads, last = n * (t + 1) / nthreads;
    std::vector<std::uint32_t>& out = local_[static_cast<std::size_t>(t)];
    out.clear();
    std::array<int, 27> adj;
    int m = 0, cached_cell = -1;
    for (std::size_t i = first; i < last; ++i) {
      const int c = cells.cell_of(p.position[i]);
      if (c != cached_cell) {  // grains are sorted by cell, so this is mostly reused
        m = cells.neighbour_cells(c, adj);
        cached_cell = c;
      }
      const std::size_t row_begin = out.size();
      const Vec3 xi = p.position[i];
      const double ri = p.radius[i] + skin;
      const bool frozen_i = p.frozen[i];
      for (int a = 0; a < m; ++a) {
        for (std::uint32_t s = start[adj[a]]; s < start[adj[a] + 1]; ++s) {
          const std::uint32_t j = sorted[s];
          if (j <= i || (frozen_i && p.frozen[j])) continue;
          const double rc = ri + p.radius[j];
          if (norm2(box.minimum_image(xi - p.position[j])) < rc * rc) out.push_back(j);
        }
      }
      std::sort(out.begin() + static_cast<std::ptrdiff_t>(row_begin), out.end());
      row_start_[i + 1] = static_cast<std::uint32_t>(out.size() - row_begin);
    }
#pragma omp barrier
#pragma omp single
    {
      for (std::size_t i = 0; i < n; ++i) row_start_[i + 1] += row_start_[i];
      neighbour_.resize(row_start_[n]);
      owner_.resize(row_start_[n]);
    }
    std::copy(out.begin(), out.end(), neighbour_.begin() + row_start_[first]);
    for (std::size_t i = first; i < last; ++i)
      std::fill(owner_.begin() + row_start_[i], owner_.begin() + row_start_[i + 1],
                static_cast<std::uint32_t>(i));
  }
}

std::int64_t PairList::find(std::uint32_t i, std::uint32_t j) const {
  const auto first = neighbour_.begin() + row_start_[i];
  const auto last = neighbour_.begin() + row_start_[i + 1];
  const auto it = std::lower_bound(first, last, j);
  return (it != last && *it == j) ? it - neighbour_.begin() : -1;
}

}  // namespace granrheo::core
