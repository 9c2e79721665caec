#include "network/contact_sample.hpp"

#include <boost/range/iterator_range.hpp>

namespace granrheo::network {

std::string_view name_of(ContactSample sample) {
  switch (sample) {
    case ContactSample::touching_free: return "touching_free";
    case ContactSample::free_free: return "free_free";
    case ContactSample::all: return "all";
  }
  return "unknown";
}

bool in_sample(const ContactGraph& graph, ContactEdge e, ContactSample sample) {
  const bool a = graph[boost::source(e, graph)].is_free();
  const bool b = graph[boost::target(e, graph)].is_free();
  switch (sample) {
    case ContactSample::touching_free: return a || b;
    case ContactSample::free_free: return a && b;
    case ContactSample::all: return true;
  }
  return false;
}

std::vector<ContactEdge> sampled_contacts(const ContactGraph& graph, ContactSample sample) {
  std::vector<ContactEdge> out;
  out.reserve(boost::num_edges(graph));
  for (const ContactEdge e : boost::make_iterator_range(boost::edges(graph)))
    if (in_sample(graph, e, sample)) out.push_back(e);
  return out;
}

std::vector<double> normal_forces_of(const ContactGraph& graph, const std::vector<ContactEdge>& contacts) {
  std::vector<double> out;
  out.reserve(contacts.size());
  for (const ContactEdge e : contacts) out.push_back(graph[e].normal_force);
  return out;
}

}  // namespace granrheo::network
