// The contact graph of a snapshot: vertices and edges as recorded, compressive contacts only by
// default, the count of graphs built, and the errors for snapshots that cannot give a network.
#include <catch2/catch.hpp>

#include "network/contact_graph.hpp"
#include "network/network_summary.hpp"
#include "network/snapshot_builder.hpp"
#include "support/error_message.hpp"

using namespace granrheo;
using namespace granrheo::network;
using granrheo::testing::message_of;
using granrheo::testing::SnapshotBuilder;
using Catch::Matchers::Contains;

TEST_CASE("The graph holds every grain and the compressive contacts", "[network][graph]") {
  SnapshotBuilder b;
  const double d = SnapshotBuilder::diameter;
  const auto plate = b.grain(0, 0, 0, 1);
  const auto g1 = b.grain(0, 0, d);
  const auto g2 = b.grain(d, 0, d);
  const auto top = b.grain(d, 0, 2 * d, 2);
  b.contact(g1, plate, 2.0, 0.3, true);
  b.contact(g1, g2, 1.0);
  b.contact(top, g2, -1e-9);  // end of unloading: slightly tensile
  const ContactGraph graph = build_contact_graph(b.snapshot);
  REQUIRE(boost::num_vertices(graph) == 4);
  REQUIRE(boost::num_edges(graph) == 2);
  CHECK(graph[0].body == Body::bottom_plate);
  CHECK(graph[1].is_free());
  CHECK(graph[3].body == Body::top_plate);
  CHECK(graph[2].id == g2);
  CHECK(graph[2].position[0] == d);
  CHECK(graph[2].radius == 0.5 * d);
  const auto [e, found] = boost::edge(1, 0, graph);
  REQUIRE(found);
  CHECK(graph[e].normal_force == 2.0);
  CHECK(graph[e].tangential_force == Approx(0.6));
  CHECK(graph[e].sliding);
  CHECK(graph[e].friction_coefficient == 0.3);
  CHECK(graph[e].i == g1);
  CHECK(graph[e].branch[2] == d);
  CHECK(graph[e].row == 0);
  CHECK(boost::degree(1, graph) == 2);

  const ContactGraph all = build_contact_graph(b.snapshot, {.keep_non_compressive = true});
  CHECK(boost::num_edges(all) == 3);
}

TEST_CASE("Every graph built is counted", "[network][graph]") {
  const SnapshotBuilder b = granrheo::testing::periodic_cubic_lattice(2, 1.0);
  const auto before = contact_graphs_built();
  (void)build_contact_graph(b.snapshot);
  CHECK(contact_graphs_built() == before + 1);
  (void)analyse_snapshots({&b.snapshot, &b.snapshot}, {});
  CHECK(contact_graphs_built() == before + 3);
  // A failed build counts nothing.
  rheometer::Snapshot none = b.snapshot;
  none.has_contacts = false;
  CHECK_THROWS_AS(build_contact_graph(none), InputError);
  CHECK(contact_graphs_built() == before + 3);
}

TEST_CASE("Snapshots that cannot give a network are refused with the reason", "[network][graph][errors]") {
  SnapshotBuilder b;
  const auto a = b.grain(0, 0, 0);
  const auto c = b.grain(1e-3, 0, 0);
  b.contact(a, c, 1.0);

  rheometer::Snapshot no_contacts = b.snapshot;
  no_contacts.has_contacts = false;
  no_contacts.contacts.clear();
  CHECK(message_of([&] { build_contact_graph(no_contacts, {}, 3); }) ==
        "snapshot 3 has no contacts: run with output.snapshot_contacts = true");
  const std::size_t index[] = {7};
  CHECK(message_of([&] { analyse_snapshots({&no_contacts}, {}, index); }) ==
        "snapshot 7 has no contacts: run with output.snapshot_contacts = true");

  rheometer::Snapshot recorded_none = b.snapshot;
  recorded_none.contacts.clear();
  CHECK_THAT(message_of([&] { build_contact_graph(recorded_none); }),
             Contains("snapshot 0 has no contacts") && Contains("no two grains touched"));

  CHECK_THAT(message_of([] { build_contact_graph(rheometer::Snapshot{}); }),
             Contains("snapshot 0 has no grains"));

  rheometer::Snapshot unknown = b.snapshot;
  unknown.contacts[0].j = 5;
  CHECK_THAT(message_of([&] { build_contact_graph(unknown); }),
             Contains("contact 0 (grains 1000, 5) names grain id 5, which is not in the snapshot"));

  rheometer::Snapshot self = b.snapshot;
  self.contacts[0].j = self.contacts[0].i;
  CHECK_THAT(message_of([&] { build_contact_graph(self); }), Contains("joins a grain to itself"));

  rheometer::Snapshot twice = b.snapshot;
  twice.id[1] = twice.id[0];
  CHECK_THAT(message_of([&] { build_contact_graph(twice); }), Contains("has grain id 1000 twice"));

  rheometer::Snapshot body = b.snapshot;
  body.body[1] = 3;
  CHECK_THAT(message_of([&] { build_contact_graph(body); }),
             Contains("grain 1001 has body = 3: allowed 0 (free), 1 (bottom plate), 2 (top plate)"));

  rheometer::Snapshot short_radius = b.snapshot;
  short_radius.radius.pop_back();
  CHECK_THAT(message_of([&] { build_contact_graph(short_radius); }),
             Contains("has 1 radius entries for 2 positions"));

  rheometer::Snapshot zero_branch = b.snapshot;
  zero_branch.contacts[0].branch = {0, 0, 0};
  CHECK_THAT(message_of([&] { build_contact_graph(zero_branch); }), Contains("zero branch vector"));

  rheometer::Snapshot tensile = b.snapshot;
  tensile.contacts[0].normal_force = -1e-9;
  CHECK_THAT(message_of([&] { analyse_snapshot(tensile, {}); }),
             Contains("snapshot 0 has no contacts in the sample (network.sample = touching_free, Fn > 0 only)"));

  // Plate grains only: no free grain to measure Z over.
  rheometer::Snapshot plates = b.snapshot;
  plates.body = {1, 2};
  CHECK_THAT(message_of([&] { analyse_snapshot(plates, {}); }),
             Contains("snapshot 0 has no free grains (body 0)"));

  CHECK(message_of([&] { analyse_snapshots({}, {}); }) ==
        "network snapshots = 0 is invalid: allowed at least one snapshot");
}

TEST_CASE("Invalid network options name the key", "[network][errors]") {
  const SnapshotBuilder b = granrheo::testing::periodic_cubic_lattice(2, 1.0);
  auto error_with = [&](auto change) {
    NetworkOptions o;
    change(o);
    return message_of([&] { analyse_snapshot(b.snapshot, o); });
  };
  CHECK(error_with([](NetworkOptions& o) { o.linear_bins = 0; }) ==
        "network.linear_bins = 0 is invalid: allowed >= 1");
  CHECK_THAT(error_with([](NetworkOptions& o) { o.pressure = -1.0; }), Contains("network.pressure = -1"));
  CHECK_THAT(error_with([](NetworkOptions& o) { o.mu_low = 0.2; }),
             Contains("network.mu_high = missing is invalid: allowed both mu_low and mu_high, or neither"));
  CHECK_THAT(error_with([](NetworkOptions& o) { o.rattler_threshold = -1; }),
             Contains("network.rattler_threshold = -1"));
  CHECK_THAT(error_with([](NetworkOptions& o) { o.tail_start_ratio = -0.5; }),
             Contains("network.tail_start_ratio = -0.5"));
}
