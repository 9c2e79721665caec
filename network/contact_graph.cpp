#include "network/contact_graph.hpp"

#include <atomic>
#include <cmath>
#include <sstream>
#include <string>
#include <unordered_map>

#include "core/errors.hpp"

namespace granrheo::network {
namespace {

std::atomic<std::uint64_t> graphs_built{0};

[[noreturn]] void fail(std::size_t snapshot_index, const std::string& what) {
  throw InputError("snapshot " + std::to_string(snapshot_index) + " " + what);
}

void require_grain_arrays(const rheometer::Snapshot& s, std::size_t k) {
  const std::size_t n = s.position.size();
  if (n == 0) fail(k, "has no grains: a contact network needs a snapshot with grains");
  auto same = [&](std::size_t size, const char* name) {
    if (size != n)
      fail(k, std::string("has ") + std::to_string(size) + " " + name + " entries for " +
                  std::to_string(n) + " positions: allowed one per grain");
  };
  same(s.radius.size(), "radius");
  same(s.id.size(), "id");
  same(s.body.size(), "body");
}

bool finite3(const std::array<double, 3>& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

}  // namespace

ContactGraph build_contact_graph(const rheometer::Snapshot& snapshot,
                                 const ContactGraphOptions& options, std::size_t k) {
  require_grain_arrays(snapshot, k);
  if (!snapshot.has_contacts)
    fail(k, "has no contacts: run with output.snapshot_contacts = true");
  if (snapshot.contacts.empty())
    fail(k, "has no contacts: contacts were recorded (output.snapshot_contacts = true) but no "
            "two grains touched");

  const std::size_t n = snapshot.position.size();
  ContactGraph graph(n);
  std::unordered_map<std::uint32_t, GrainVertex> vertex_of;
  vertex_of.reserve(n);
  for (std::size_t v = 0; v < n; ++v) {
    const std::uint8_t body = snapshot.body[v];
    if (body > 2) {
      std::ostringstream msg;
      msg << "grain " << snapshot.id[v] << " has body = " << int(body)
          << ": allowed 0 (free), 1 (bottom plate), 2 (top plate)";
      fail(k, msg.str());
    }
    if (!vertex_of.emplace(snapshot.id[v], v).second)
      fail(k, "has grain id " + std::to_string(snapshot.id[v]) + " twice: allowed unique ids");
    GrainProperties& g = graph[v];
    g.id = snapshot.id[v];
    g.body = static_cast<Body>(body);
    g.radius = snapshot.radius[v];
    g.position = snapshot.position[v];
  }

  for (std::size_t c = 0; c < snapshot.contacts.size(); ++c) {
    const rheometer::ContactRow& row = snapshot.contacts[c];
    const std::string which = "contact " + std::to_string(c) + " (grains " +
                              std::to_string(row.i) + ", " + std::to_string(row.j) + ")";
    const auto vi = vertex_of.find(row.i), vj = vertex_of.find(row.j);
    if (vi == vertex_of.end() || vj == vertex_of.end())
      fail(k, which + " names grain id " + std::to_string(vi == vertex_of.end() ? row.i : row.j) +
                  ", which is not in the snapshot");
    if (row.i == row.j) fail(k, which + " joins a grain to itself: allowed two distinct grains");
    if (!std::isfinite(row.normal_force) || !std::isfinite(row.tangential_force) ||
        !std::isfinite(row.friction_coefficient) || !finite3(row.branch))
      fail(k, which + " holds a non-finite force, friction coefficient or branch vector");
    if (row.branch[0] == 0.0 && row.branch[1] == 0.0 && row.branch[2] == 0.0)
      fail(k, which + " has a zero branch vector: allowed x_i - x_j != 0");
    if (!(row.normal_force > 0.0) && !options.keep_non_compressive) continue;
    ContactProperties p;
    p.i = row.i;
    p.j = row.j;
    p.normal_force = row.normal_force;
    p.tangential_force = row.tangential_force;
    p.sliding = row.sliding != 0;
    p.friction_coefficient = row.friction_coefficient;
    p.branch = row.branch;
    p.row = c;
    boost::add_edge(vi->second, vj->second, p, graph);
  }
  graphs_built.fetch_add(1, std::memory_order_relaxed);
  return graph;
}

std::uint64_t contact_graphs_built() { return graphs_built.load(std::memory_order_relaxed); }

}  // namespace granrheo::network
