#pragma once
// Coordination number of the free grains, with and without rattlers (SPEC §5).
#include <cstddef>
#include <limits>

#include "network/contact_graph.hpp"

namespace granrheo::network {

struct Coordination {
  std::size_t free_grains = 0;  ///< N, grains with body 0
  /// [-] Z = 2 C / N with rattlers: the contacts of every free grain summed over the free
  /// grains, over N (a free-free contact counts twice, a free-plate contact once).
  double coordination = 0.0;
  int rattler_threshold = 4;    ///< a rattler has fewer contacts than this
  std::size_t rattlers = 0;     ///< free grains removed as rattlers
  /// [-] Z of the free grains left after removing rattlers, counting only their contacts with
  /// grains left (plate grains are never removed); NaN when every free grain is a rattler.
  double coordination_without_rattlers = std::numeric_limits<double>::quiet_NaN();
};

/// Z over the edges of the graph (by default the compressive contacts). Rattlers are removed
/// iteratively: a free grain with fewer than `rattler_threshold` contacts (>= 0) is removed,
/// its neighbours lose that contact, until every free grain left has at least the threshold.
/// InputError when the graph has no free grain.
Coordination coordination_of(const ContactGraph& graph, int rattler_threshold);

}  // namespace granrheo::network
