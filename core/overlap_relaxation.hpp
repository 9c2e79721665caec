#pragma once
// Geometric overlap removal for random packings: grains are binned into cells (edge
// >= 2 R_max + skin), and each sweep visits the cells in 27 colour classes (cell coordinates
// modulo 3), so that the neighbourhoods of the cells of one class are disjoint and are relaxed
// in parallel; each overlapping pair is pushed apart along its line of centres in turn
// (Gauss-Seidel).
// Only cells whose neighbourhood moved in the last sweep are visited, so the cost of a sweep
// falls with the number of overlaps left. O(N) memory and work per sweep, and the result
// does not depend on the thread count.
#include <array>
#include <cstdint>
#include <vector>

#include "core/box.hpp"
#include "core/particles.hpp"

namespace granrheo::core {

struct RelaxationResult {
  double worst_overlap = 0.0;  ///< [m] largest overlap seen in the last sweep
  int sweeps = 0;              ///< sweeps taken
};

class OverlapRelaxation {
 public:
  /// A pair is pushed apart by this multiple of its overlap: 1.8 converges in about a third
  /// of the sweeps of a plain push (1.02) on the way to phi = 0.6; 2.4 diverges.
  static constexpr double over_relaxation = 1.8;

  /// Relaxes grains [first, n) of p (the others stay fixed but push) inside box (hard faces
  /// on non-periodic axes). skin [m]: the cells' margin; grains are re-binned after moving
  /// skin/2.
  OverlapRelaxation(const Particles& p, const Box& box, std::size_t first, double skin);

  /// Sweeps until no overlap exceeds tolerance [m] or max_sweeps, with the radii of the
  /// relaxed grains multiplied by scale.
  RelaxationResult relax(double scale, double tolerance, int max_sweeps);

  /// Writes the relaxed positions back (wrapped into the box on periodic axes).
  void store(Particles& p) const;

 private:
  void bin();
  int cell_coordinate(double x, int axis) const;
  int neighbour_cells(int c, std::array<int, 27>& out) const;
  void build_pairs();
  /// Pushes apart the overlapping pairs (s, t > s) of grain s; returns the largest overlap
  /// met [m].
  double relax_pairs_of(std::uint32_t s, double push_above, double& drift2);
  /// Records that grain s moved this sweep.
  void moved(std::uint32_t s, double& drift2);

  Box box_;
  double skin_;
  std::array<int, 3> dims_{1, 1, 1};
  Vec3 inv_cell_{};
  // Grains in cell order: position, full and scaled radius, original index, movable flag.
  std::vector<double> x_, y_, z_, radius_, scaled_;
  std::vector<std::uint32_t> index_;
  std::vector<std::uint8_t> movable_;
  std::vector<std::int64_t> grain_moved_;  // sweep at which the grain last moved
  std::vector<Vec3> binned_at_;            // position at the last binning
  double max_drift2_ = 0.0;                // [m^2] largest squared drift since then
  std::vector<std::uint32_t> cell_start_, cell_of_;
  std::vector<std::uint32_t> pair_start_, partner_;  // half list of each grain (CSR)
  std::vector<std::int64_t> cell_moved_;   // sweep at which a grain of the cell last moved
  std::array<std::vector<std::uint32_t>, 27> colour_;  // cells of each colour class
  std::int64_t sweep_ = 0;                  // sweeps over all calls of relax()
};

}  // namespace granrheo::core
