#pragma once
// The contact network of one snapshot as a Boost.Graph (SPEC §5): grains are the vertices,
// contacts the edges, carrying their forces. A graph is built only where a network observable is
// asked for; contact_graphs_built() counts them so that a test can show a run without network
// observables builds none.
#include <array>
#include <boost/graph/adjacency_list.hpp>
#include <cstddef>
#include <cstdint>

#include "rheometer/run_file.hpp"

namespace granrheo::network {

/// The body a grain belongs to (Snapshot::body).
enum class Body : std::uint8_t { free = 0, bottom_plate = 1, top_plate = 2 };

/// One grain of the snapshot (vertex k is grain k of the snapshot's arrays).
struct GrainProperties {
  std::uint32_t id = 0;              ///< persistent grain id
  Body body = Body::free;
  double radius = 0.0;               ///< [m]
  std::array<double, 3> position{};  ///< [m] wrapped into the box

  bool is_free() const { return body == Body::free; }
};

/// One contact between grains i and j (force on i from j).
struct ContactProperties {
  std::uint32_t i = 0, j = 0;         ///< persistent grain ids; branch = x_i - x_j
  double normal_force = 0.0;          ///< [N] Fn, total (elastic + damping), > 0 in compression
  double tangential_force = 0.0;      ///< [N] |Ft|
  bool sliding = false;               ///< |Ft| at the Coulomb limit
  double friction_coefficient = 0.0;  ///< [-] mu_p(Fn) of the law at this contact
  std::array<double, 3> branch{};     ///< [m] x_i - x_j (minimum image, periodic in x and y)
  std::size_t row = 0;                ///< index of the contact in Snapshot::contacts
};

/// Undirected multigraph (two grains may share more than one recorded contact, e.g. a grain and
/// its periodic image in a thin box).
using ContactGraph = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS,
                                           GrainProperties, ContactProperties>;
using GrainVertex = boost::graph_traits<ContactGraph>::vertex_descriptor;
using ContactEdge = boost::graph_traits<ContactGraph>::edge_descriptor;

struct ContactGraphOptions {
  /// Keep contacts with Fn <= 0 (at the end of unloading the damped force can be slightly
  /// negative); by default only compressive contacts (Fn > 0) become edges.
  bool keep_non_compressive = false;
};

/// The contact graph of a snapshot: one vertex per grain (same order as the snapshot's arrays),
/// one edge per contact kept. `snapshot_index` only names the snapshot in error messages.
/// Throws InputError for a snapshot without grains, without contacts (not recorded, or none
/// recorded), with arrays of unequal length, an unknown body, duplicate grain ids, or a contact
/// naming an unknown grain, a grain twice, or holding a non-finite value or a zero branch.
ContactGraph build_contact_graph(const rheometer::Snapshot& snapshot,
                                 const ContactGraphOptions& options = {},
                                 std::size_t snapshot_index = 0);

/// Number of contact graphs built by build_contact_graph in this process so far.
std::uint64_t contact_graphs_built();

}  // namespace granrheo::network
