#include "network/coordination.hpp"

#include <boost/range/iterator_range.hpp>
#include <vector>

#include "core/errors.hpp"

namespace granrheo::network {

Coordination coordination_of(const ContactGraph& graph, int rattler_threshold) {
  require(rattler_threshold >= 0, "network.rattler_threshold", rattler_threshold, ">= 0 contacts");
  Coordination z;
  z.rattler_threshold = rattler_threshold;
  const std::size_t n = boost::num_vertices(graph);
  std::vector<std::size_t> contacts(n, 0);
  std::size_t total = 0;
  for (GrainVertex v = 0; v < n; ++v) {
    if (!graph[v].is_free()) continue;
    ++z.free_grains;
    contacts[v] = boost::out_degree(v, graph);
    total += contacts[v];
  }
  require(z.free_grains > 0, "network free grains", 0,
          "at least one free grain (body 0): Z is measured over free grains");
  z.coordination = static_cast<double>(total) / static_cast<double>(z.free_grains);

  // Peel rattlers: each removal may take a neighbour below the threshold.
  const auto threshold = static_cast<std::size_t>(rattler_threshold);
  std::vector<char> removed(n, 0);
  std::vector<GrainVertex> queue;
  for (GrainVertex v = 0; v < n; ++v)
    if (graph[v].is_free() && contacts[v] < threshold) {
      removed[v] = 1;
      queue.push_back(v);
    }
  while (!queue.empty()) {
    const GrainVertex v = queue.back();
    queue.pop_back();
    ++z.rattlers;
    for (const ContactEdge e : boost::make_iterator_range(boost::out_edges(v, graph))) {
      const GrainVertex u = boost::target(e, graph);
      if (!graph[u].is_free() || removed[u]) continue;
      --contacts[u];
      if (contacts[u] < threshold) {
        removed[u] = 1;
        queue.push_back(u);
      }
    }
  }
  std::size_t kept = 0, kept_contacts = 0;
  for (GrainVertex v = 0; v < n; ++v) {
    if (!graph[v].is_free() || removed[v]) continue;
    ++kept;
    kept_contacts += contacts[v];
  }
  if (kept > 0)
    z.coordination_without_rattlers = static_cast<double>(kept_contacts) / static_cast<double>(kept);
  return z;
}

}  // namespace granrheo::network
