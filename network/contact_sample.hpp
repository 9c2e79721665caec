#pragma once
// Which contacts of the graph enter the force statistics, the friction statistics and the
// fabric tensor.
#include <string_view>
#include <vector>

#include "network/contact_graph.hpp"

namespace granrheo::network {

enum class ContactSample {
  touching_free,  ///< at least one grain free (default: excludes contacts inside a plate)
  free_free,      ///< both grains free (no contacts with the plates)
  all,            ///< every edge of the graph
};

/// "touching_free", "free_free" or "all".
std::string_view name_of(ContactSample sample);

/// True when the contact e belongs to the sample.
bool in_sample(const ContactGraph& graph, ContactEdge e, ContactSample sample);

/// The contacts of the sample, in edge order.
std::vector<ContactEdge> sampled_contacts(const ContactGraph& graph, ContactSample sample);

/// [N] Fn of the given contacts, in the same order.
std::vector<double> normal_forces_of(const ContactGraph& graph, const std::vector<ContactEdge>& contacts);

}  // namespace granrheo::network
