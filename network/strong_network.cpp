#include "network/strong_network.hpp"

#include <algorithm>
#include <boost/graph/connected_components.hpp>
#include <boost/graph/filtered_graph.hpp>
#include <boost/range/iterator_range.hpp>
#include <cmath>
#include <vector>

#include "core/errors.hpp"

namespace granrheo::network {
namespace {

struct StrongContact {
  const ContactGraph* graph = nullptr;
  double threshold = 0.0;
  bool operator()(ContactEdge e) const {
    const ContactGraph& g = *graph;
    return g[e].normal_force > threshold &&
           (g[boost::source(e, g)].is_free() || g[boost::target(e, g)].is_free());
  }
};

struct TouchesStrongContact {
  const std::vector<char>* touches = nullptr;
  bool operator()(GrainVertex v) const { return (*touches)[v] != 0; }
};

}  // namespace

StrongNetwork strong_network_of(const ContactGraph& graph, double threshold) {
  require(!std::isnan(threshold), "network strong-contact threshold", threshold, "a force [N]");
  StrongNetwork s;
  s.threshold = threshold;
  const StrongContact strong{&graph, threshold};
  std::vector<char> touches(boost::num_vertices(graph), 0);
  for (const ContactEdge e : boost::make_iterator_range(boost::edges(graph))) {
    const bool free_contact = graph[boost::source(e, graph)].is_free() ||
                              graph[boost::target(e, graph)].is_free();
    s.candidates += free_contact;
    if (!strong(e)) continue;
    ++s.contacts;
    touches[boost::source(e, graph)] = 1;
    touches[boost::target(e, graph)] = 1;
  }
  s.grains = static_cast<std::size_t>(std::count(touches.begin(), touches.end(), 1));
  if (s.contacts == 0) return s;

  const boost::filtered_graph<ContactGraph, StrongContact, TouchesStrongContact> network(
      graph, strong, TouchesStrongContact{&touches});
  std::vector<int> component(boost::num_vertices(graph), -1);
  s.components = static_cast<std::size_t>(boost::connected_components(
      network, boost::make_iterator_property_map(component.begin(), boost::get(boost::vertex_index, graph))));

  std::vector<std::size_t> size(s.components, 0);
  std::vector<char> bottom(s.components, 0), top(s.components, 0);
  for (GrainVertex v = 0; v < boost::num_vertices(graph); ++v) {
    if (component[v] < 0) continue;
    const auto c = static_cast<std::size_t>(component[v]);
    ++size[c];
    if (graph[v].body == Body::bottom_plate) bottom[c] = 1;
    if (graph[v].body == Body::top_plate) top[c] = 1;
  }
  s.largest_component = *std::max_element(size.begin(), size.end());
  for (std::size_t c = 0; c < s.components; ++c) s.percolates = s.percolates || (bottom[c] && top[c]);
  return s;
}

}  // namespace granrheo::network
