#include "core/overlap_relaxation.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/cell_list.hpp"
#include "core/errors.hpp"

namespace granrheo::core {

namespace {

// Maps x into [lo, lo + L) along a periodic axis.
double wrap_coordinate(double x, double lo, double length) {
  double y = x - length * std::floor((x - lo) / length);
  return y >= lo + length ? lo : y;
}

}  // namespace

OverlapRelaxation::OverlapRelaxation(const Particles& p, const Box& box, std::size_t first, double skin)
    : box_(box), skin_(skin) {
  const std::size_t n = p.size();
  double rmax = 0.0;
  for (double r : p.radius) rmax = std::max(rmax, r);
  const double cell = 2.0 * rmax + skin;
  for (int k = 0; k < 3; ++k)
    require(!box.periodic(k) || box.length(k) > 4.0 * rmax,
            std::string("periodic box length along ") + "xyz"[k],
            box.length(k), "> 2 d_max (a grain would overlap two images of another)");
  for (int k = 0; k < 3; ++k) {
    int m = std::clamp(static_cast<int>(std::floor(box.length(k) / cell)), 1, 4096);
    // Periodic axes need a multiple of 3 so that the colour classes hold across the wrap.
    if (box.periodic(k) && m > 3) m -= m % 3;
    dims_[k] = m;
    inv_cell_[k] = dims_[k] / box.length(k);
  }
  x_.resize(n), y_.resize(n), z_.resize(n), radius_.resize(n), scaled_.resize(n);
  index_.resize(n), movable_.resize(n);
  grain_moved_.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    x_[i] = p.position[i].x, y_[i] = p.position[i].y, z_[i] = p.position[i].z;
    radius_[i] = p.radius[i];
    index_[i] = static_cast<std::uint32_t>(i);
    movable_[i] = i >= first;
  }
  const std::size_t ncell = static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2];
  cell_moved_.assign(ncell, 0);
  for (int cz = 0; cz < dims_[2]; ++cz)
    for (int cy = 0; cy < dims_[1]; ++cy)
      for (int cx = 0; cx < dims_[0]; ++cx)
        colour_[cx % 3 + 3 * (cy % 3) + 9 * (cz % 3)].push_back(
            static_cast<std::uint32_t>((cz * dims_[1] + cy) * dims_[0] + cx));
  bin();
}

int OverlapRelaxation::cell_coordinate(double x, int axis) const {
  const int c = static_cast<int>(std::floor((x - box_.lo()[axis]) * inv_cell_[axis]));
  return std::clamp(c, 0, dims_[axis] - 1);
}

// Wraps positions and sorts the grains by cell (counting sort, stable).
void OverlapRelaxation::bin() {
  const std::size_t n = x_.size(), ncell = cell_moved_.size();
  std::vector<std::uint32_t> cell(n);
  cell_start_.assign(ncell + 1, 0);
  double* coordinate[3] = {x_.data(), y_.data(), z_.data()};
  for (std::size_t i = 0; i < n; ++i) {
    int c[3];
    for (int k = 0; k < 3; ++k) {
      double& v = coordinate[k][i];
      if (box_.periodic(k)) v = wrap_coordinate(v, box_.lo()[k], box_.length(k));
      c[k] = cell_coordinate(v, k);
    }
    cell[i] = static_cast<std::uint32_t>((c[2] * dims_[1] + c[1]) * dims_[0] + c[0]);
    ++cell_start_[cell[i] + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
  std::vector<std::uint32_t> slot(n), fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) slot[i] = fill[cell[i]]++;
  auto permute = [&](auto& v) {
    auto old = v;
    for (std::size_t i = 0; i < n; ++i) v[slot[i]] = old[i];
  };
  permute(x_), permute(y_), permute(z_), permute(radius_), permute(scaled_), permute(index_);
  permute(movable_);
  permute(grain_moved_);
  // A cell moved when one of its grains did, whatever cell that grain was in then.
  std::fill(cell_moved_.begin(), cell_moved_.end(), std::numeric_limits<std::int64_t>::min());
  for (std::size_t c = 0; c < ncell; ++c)
    for (std::uint32_t s = cell_start_[c]; s < cell_start_[c + 1]; ++s)
      cell_moved_[c] = std::max(cell_moved_[c], grain_moved_[s]);
  cell_of_.resize(n);
  for (std::size_t c = 0; c < ncell; ++c)
    std::fill(cell_of_.begin() + cell_start_[c], cell_of_.begin() + cell_start_[c + 1],
              static_cast<std::uint32_t>(c));
  max_drift2_ = 0.0;
  binned_at_.resize(n);
  for (std::size_t i = 0; i < n; ++i) binned_at_[i] = {x_[i], y_[i], z_[i]};
  build_pairs();
}

// Half list: partners t > s within R_s + R_t + skin (full radii), not both fixed. Counted,
// then filled, both in parallel over grains.
void OverlapRelaxation::build_pairs() {
  const std::size_t n = x_.size();
  pair_start_.assign(n + 1, 0);
  auto scan = [&](std::uint32_t s, auto&& keep) {
    std::array<int, 27> adj;
    const int m = neighbour_cells(static_cast<int>(cell_of_[s]), adj);
    const Vec3 xs{x_[s], y_[s], z_[s]};
    for (int a = 0; a < m; ++a)
      for (std::uint32_t t = std::max(cell_start_[adj[a]], s + 1); t < cell_start_[adj[a] + 1]; ++t) {
        if (!movable_[s] && !movable_[t]) continue;
        const double reach = radius_[s] + radius_[t] + skin_;
        if (norm2(box_.minimum_image(xs - Vec3{x_[t], y_[t], z_[t]})) < reach * reach) keep(t);
      }
  };
#pragma omp parallel for schedule(static)
  for (std::size_t s = 0; s < n; ++s) {
    std::uint32_t count = 0;
    scan(static_cast<std::uint32_t>(s), [&](std::uint32_t) { ++count; });
    pair_start_[s + 1] = count;
  }
  for (std::size_t s = 0; s < n; ++s) pair_start_[s + 1] += pair_start_[s];
  partner_.resize(pair_start_[n]);
#pragma omp parallel for schedule(static)
  for (std::size_t s = 0; s < n; ++s) {
    std::uint32_t k = pair_start_[s];
    scan(static_cast<std::uint32_t>(s), [&](std::uint32_t t) { partner_[k++] = t; });
  }
}

int OverlapRelaxation::neighbour_cells(int c, std::array<int, 27>& out) const {
  const int m = adjacent_cells(dims_, box_, c, out);
  const auto self = std::find(out.begin(), out.begin() + m, c);
  std::rotate(out.begin(), self, self + 1);  // c first, the others in grid order
  return m;
}

// Pairs (s, t) with t after s in cell order, so each pair is met once a sweep; both grains
// move apart along the line of centres (half each, or all of it for a fixed partner).
double OverlapRelaxation::relax_pairs_of(std::uint32_t s, double push_above, double& drift2) {
  Vec3 xs{x_[s], y_[s], z_[s]};
  const double rs = scaled_[s];
  const bool free_s = movable_[s];
  bool moved_s = false;
  double worst = 0.0;
  for (std::uint32_t k = pair_start_[s]; k < pair_start_[s + 1]; ++k) {
    const std::uint32_t t = partner_[k];
    Vec3 xt{x_[t], y_[t], z_[t]};
    const Vec3 d = box_.minimum_image(xs - xt);
    const double reach = rs + scaled_[t];
    const double r2 = norm2(d);
    if (r2 >= reach * reach) continue;
    const double r = std::sqrt(r2);
    const double overlap = reach - r;
    worst = std::max(worst, overlap);
    if (overlap <= push_above) continue;
    const Vec3 u = r > 0.0 ? (1.0 / r) * d : Vec3{1.0, 0.0, 0.0};
    // Over-relaxed: the pair is pushed apart by over_relaxation x its overlap.
    const double push = over_relaxation * overlap;
    const bool free_t = movable_[t];
    const double ws = free_s && free_t ? 0.5 : (free_s ? 1.0 : 0.0);
    if (free_s) {
      xs += (ws * push) * u;
      box_.clamp_to_faces(xs, rs);
      moved_s = true;
    }
    if (free_t) {
      xt -= ((1.0 - ws) * push) * u;
      box_.clamp_to_faces(xt, scaled_[t]);
      x_[t] = xt.x, y_[t] = xt.y, z_[t] = xt.z;
      moved(t, drift2);
    }
  }
  if (moved_s) {
    x_[s] = xs.x, y_[s] = xs.y, z_[s] = xs.z;
    moved(s, drift2);
  }
  return worst;
}

void OverlapRelaxation::moved(std::uint32_t s, double& drift2) {
  grain_moved_[s] = sweep_;
  cell_moved_[cell_of_[s]] = sweep_;
  drift2 = std::max(drift2, norm2(Vec3{x_[s], y_[s], z_[s]} - binned_at_[s]));
}

RelaxationResult OverlapRelaxation::relax(double scale, double tolerance, int max_sweeps) {
  const std::size_t n = x_.size();
  // Every cell is visited in the first sweep; grains grown into a hard face are moved off it.
  ++sweep_;
  std::fill(cell_moved_.begin(), cell_moved_.end(), sweep_);
  double drift2 = max_drift2_;
  for (std::uint32_t s = 0; s < n; ++s) {
    scaled_[s] = movable_[s] ? scale * radius_[s] : radius_[s];
    if (!movable_[s]) continue;
    Vec3 x{x_[s], y_[s], z_[s]};
    box_.clamp_to_faces(x, scaled_[s]);
    if (x.z == z_[s] && x.y == y_[s] && x.x == x_[s]) continue;
    x_[s] = x.x, y_[s] = x.y, z_[s] = x.z;
    moved(s, drift2);
  }
  max_drift2_ = drift2;
  if (4.0 * max_drift2_ > skin_ * skin_) bin();
  RelaxationResult result;
  // Only overlaps above the tolerance are pushed, so a sweep that finds none moved nothing
  // and the packing it saw is the one returned.
  const double push_above = tolerance;
  for (int k = 0; k < max_sweeps; ++k) {
    ++sweep_;
    double worst = 0.0, drift2 = max_drift2_;
    for (const auto& cells : colour_) {
#pragma omp parallel for schedule(dynamic, 8) reduction(max : worst, drift2)
      for (std::size_t q = 0; q < cells.size(); ++q) {
        const int c = static_cast<int>(cells[q]);
        std::array<int, 27> adj;
        const int m = neighbour_cells(c, adj);
        bool dirty = false;
        for (int a = 0; a < m && !dirty; ++a) dirty = cell_moved_[adj[a]] >= sweep_ - 1;
        if (!dirty) continue;
        for (std::uint32_t s = cell_start_[c]; s < cell_start_[c + 1]; ++s)
          worst = std::max(worst, relax_pairs_of(s, push_above, drift2));
      }
    }
    result.worst_overlap = worst;
    result.sweeps = k + 1;
    max_drift2_ = drift2;
    if (worst <= tolerance) break;
    if (4.0 * drift2 > skin_ * skin_) bin();
  }
  return result;
}

void OverlapRelaxation::store(Particles& p) const {
  for (std::size_t s = 0; s < x_.size(); ++s) {
    if (!movable_[s]) continue;
    Vec3 x{x_[s], y_[s], z_[s]};
    for (int k = 0; k < 3; ++k)
      if (box_.periodic(k)) x[k] = wrap_coordinate(x[k], box_.lo()[k], box_.length(k));
    p.position[index_[s]] = x;
  }
}

}  // namespace granrheo::core
