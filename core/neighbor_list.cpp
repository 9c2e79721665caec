#include "core/neighbor_list.hpp"

#include <omp.h>

#include <limits>
#include <sstream>

#include "core/errors.hpp"
#include "core/simd.hpp"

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

  // A copy of the grains in cell order (structure of arrays), so that the candidates of three
  // cells along x are one contiguous run tested a SIMD pack at a time; padded by one pack
  // that no test accepts.
  constexpr int W = simd::width;
  const auto& sorted = cells.sorted();
  const double far = std::numeric_limits<double>::infinity();
  for (auto* v : {&bx_, &by_, &bz_, &br_}) resize_tight(*v, n + W);
  resize_tight(bj_, n + W);
#pragma omp parallel for schedule(static)
  for (std::size_t s = 0; s < n + W; ++s) {
    if (s < n) {
      const std::uint32_t j = sorted[s];
      bx_[s] = p.position[j].x, by_[s] = p.position[j].y, bz_[s] = p.position[j].z;
      br_[s] = p.radius[j], bj_[s] = j;
    } else {
      bx_[s] = by_[s] = bz_[s] = far, br_[s] = 0.0, bj_[s] = 0;
    }
  }

  row_start_.assign(n + 1, 0);
  // One pass: each thread fills the rows of its contiguous block into a local buffer, then
  // the buffers are concatenated in order. The first block is written in place (the old list
  // is no longer needed), which saves its buffer.
  const int nthreads = omp_get_max_threads();
  local_.resize(static_cast<std::size_t>(nthreads));
#pragma omp parallel num_threads(nthreads)
  {
    using simd::Pack;
    const auto aligned = std::experimental::element_aligned;
    const int t = omp_get_thread_num();
    const std::size_t first = n * t / nthreads, last = n * (t + 1) / nthreads;
    std::vector<std::uint32_t>& out = t == 0 ? neighbour_ : local_[static_cast<std::size_t>(t)];
    std::size_t used = 0;
    out.resize(std::max<std::size_t>(out.size(), 64));
    // Runs [begin, end) of binned grains in the cells about the current one: for each of the
    // up to 9 (y, z) rows, the cells cx-1 .. cx+1 (one or two runs with the periodic wrap).
    std::array<std::array<std::uint32_t, 2>, 18> runs;
    int nruns = 0, cached_cell = -1;
    for (std::size_t i = first; i < last; ++i) {
      const int c = cells.cell_of(p.position[i]);
      if (c != cached_cell) {
        nruns = cells.neighbour_runs(c, runs);
        cached_cell = c;
      }
      const std::size_t row_begin = used;
      const BasicVec3<Pack> xi{Pack(p.position[i].x), Pack(p.position[i].y), Pack(p.position[i].z)};
      const Pack ri(p.radius[i] + skin);
      const std::uint32_t index_i = static_cast<std::uint32_t>(i);
      const bool frozen_i = p.frozen[i];
      for (int r = 0; r < nruns; ++r) {
        const std::uint32_t begin = runs[static_cast<std::size_t>(r)][0], end = runs[static_cast<std::size_t>(r)][1];
        for (std::uint32_t s = begin; s < end; s += W) {
          const BasicVec3<Pack> d = box.minimum_image(BasicVec3<Pack>{
              xi.x - Pack(bx_.data() + s, aligned), xi.y - Pack(by_.data() + s, aligned),
              xi.z - Pack(bz_.data() + s, aligned)});
          const Pack rc = ri + Pack(br_.data() + s, aligned);
          unsigned bits = simd::less_bits(norm2(d), rc * rc) & simd::greater_bits(bj_.data() + s, index_i);
          const std::uint32_t left = end - s;
          if (left < static_cast<std::uint32_t>(W)) bits &= (1u << left) - 1u;
          if (frozen_i)  // frozen-frozen pairs never interact (wall grains are few)
            for (unsigned b = bits; b; b &= b - 1)
              if (p.frozen[bj_[s + static_cast<std::uint32_t>(__builtin_ctz(b))]]) bits &= ~(b & -b);
          if (!bits) continue;
          if (used + W > out.size()) resize_tight(out, out.size() + out.size() / 4 + W);
          used += static_cast<std::size_t>(simd::compress_store(out.data() + used, bits, bj_.data() + s));
        }
      }
      std::sort(out.begin() + static_cast<std::ptrdiff_t>(row_begin), out.begin() + static_cast<std::ptrdiff_t>(used));
      row_start_[i + 1] = static_cast<std::uint32_t>(used - row_begin);
    }
#pragma omp barrier
#pragma omp single
    {
      for (std::size_t i = 0; i < n; ++i) row_start_[i + 1] += row_start_[i];
      resize_tight(neighbour_, row_start_[n]);
      resize_tight(owner_, row_start_[n]);
    }
    if (t > 0) std::copy(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(used), neighbour_.begin() + row_start_[first]);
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
