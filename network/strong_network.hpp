#pragma once
// The strong force network (SPEC §5): contacts with Fn above a threshold (<Fn>), its
// connected components and whether one of them bridges the plates.
#include <cstddef>

#include "network/contact_graph.hpp"

namespace granrheo::network {

struct StrongNetwork {
  double threshold = 0.0;          ///< [N] a contact is strong when Fn > threshold
  std::size_t candidates = 0;      ///< contacts touching at least one free grain
  std::size_t contacts = 0;        ///< strong contacts among them
  std::size_t grains = 0;          ///< grains (free or plate) touching a strong contact
  std::size_t components = 0;      ///< connected components of the strong network
  std::size_t largest_component = 0;  ///< grains in the largest component
  /// A component holds at least one bottom-plate grain and one top-plate grain.
  bool percolates = false;
};

/// The strong network of the graph: contacts touching at least one free grain (none inside a
/// plate) with Fn > threshold [N], components by boost::connected_components on the graph
/// filtered to those contacts and the grains they touch. Plate grains are vertices of their own
/// (a plate is not merged into one vertex, which would join every chain touching it).
StrongNetwork strong_network_of(const ContactGraph& graph, double threshold);

}  // namespace granrheo::network
