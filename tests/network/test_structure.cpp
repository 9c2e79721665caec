// Structure of the contact network on hand-built snapshots: coordination with and without
// rattlers, the strong network (components, percolation between the plates) and the fabric.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "network/contact_graph.hpp"
#include "network/coordination.hpp"
#include "network/fabric.hpp"
#include "network/network_summary.hpp"
#include "network/snapshot_builder.hpp"
#include "network/strong_network.hpp"

using namespace granrheo;
using namespace granrheo::network;
using granrheo::testing::periodic_cubic_lattice;
using granrheo::testing::SnapshotBuilder;

namespace {

const double d = SnapshotBuilder::diameter;

/// n x n x n block of free grains, not periodic: contacts between nearest neighbours only.
SnapshotBuilder open_cubic_block(int n, double fn) {
  SnapshotBuilder b;
  auto id = [n](int x, int y, int z) { return static_cast<std::uint32_t>(1000 + (x * n + y) * n + z); };
  for (int x = 0; x < n; ++x)
    for (int y = 0; y < n; ++y)
      for (int z = 0; z < n; ++z) b.grain(x * d, y * d, z * d);
  for (int x = 0; x < n; ++x)
    for (int y = 0; y < n; ++y)
      for (int z = 0; z < n; ++z) {
        if (x + 1 < n) b.contact(id(x, y, z), id(x + 1, y, z), fn);
        if (y + 1 < n) b.contact(id(x, y, z), id(x, y + 1, z), fn);
        if (z + 1 < n) b.contact(id(x, y, z), id(x, y, z + 1), fn);
      }
  return b;
}

/// Bottom-plate grain, three free grains above it, top-plate grain: contacts of 3 N along the
/// column (the F2-F3 one left out with `gap`), plus two weak side contacts of 0.5 N.
SnapshotBuilder plate_to_plate_chain(bool gap) {
  SnapshotBuilder b;
  const auto bottom = b.grain(0, 0, 0, 1);
  const auto f1 = b.grain(0, 0, d);
  const auto f2 = b.grain(0, 0, 2 * d);
  const auto f3 = b.grain(0, 0, gap ? 3.1 * d : 3 * d);
  const auto top = b.grain(0, 0, 4 * d, 2);
  const auto s1 = b.grain(d, 0, d);
  const auto s2 = b.grain(d, 0, 2 * d);
  b.contact(f1, bottom, 3.0);
  b.contact(f2, f1, 3.0);
  if (!gap) b.contact(f3, f2, 3.0);
  b.contact(top, f3, 3.0);
  b.contact(s1, f1, 0.5);
  b.contact(s2, f2, 0.5);
  return b;
}

}  // namespace

TEST_CASE("Periodic simple cubic lattice: Z = 6, isotropic fabric", "[network][structure]") {
  const SnapshotBuilder b = periodic_cubic_lattice(4, 1.0);
  const ContactGraph graph = build_contact_graph(b.snapshot);
  const Coordination z = coordination_of(graph, 4);
  CHECK(z.free_grains == 64);
  CHECK(z.coordination == 6.0);
  CHECK(z.rattlers == 0);
  CHECK(z.coordination_without_rattlers == 6.0);

  const Fabric f = fabric_of(graph, sampled_contacts(graph, ContactSample::touching_free));
  for (int a = 0; a < 3; ++a)
    for (int c = 0; c < 3; ++c) CHECK(f.tensor[a][c] == Approx(a == c ? 1.0 / 3.0 : 0.0).margin(1e-15));
  for (double lambda : f.eigenvalues) CHECK(lambda == Approx(1.0 / 3.0).epsilon(1e-12));
  CHECK(f.anisotropy == Approx(0.0).margin(1e-12));

  // All forces equal: nothing is above the mean, the strong network is empty.
  const SnapshotNetwork s = analyse_snapshot(b.snapshot, {});
  CHECK(s.strong.contacts == 0);
  CHECK(s.strong.components == 0);
  CHECK(!s.strong.percolates);
  CHECK(s.forces.tail.count == 0);
  CHECK(std::isnan(s.forces.tail.decay_force));
}

TEST_CASE("Open cubic block: interior grains have 6 contacts, Z = 2C/N", "[network][structure]") {
  const SnapshotBuilder b = open_cubic_block(3, 1.0);
  const ContactGraph graph = build_contact_graph(b.snapshot);
  CHECK(boost::degree(13, graph) == 6);  // the centre (1, 1, 1)
  CHECK(boost::degree(0, graph) == 3);   // a corner
  // C = 3 (n - 1) n^2 = 54 contacts over N = 27 grains.
  CHECK(coordination_of(graph, 3).coordination == Approx(2.0 * 54 / 27));
  // Threshold 3 keeps the corners (3 contacts): nothing is removed.
  CHECK(coordination_of(graph, 3).rattlers == 0);
  // Threshold 4 peels the block layer by layer: corners (3), then edges (4 - 2), faces
  // (5 - 4), the centre (6 - 6): every grain is a rattler.
  const Coordination peeled = coordination_of(graph, 4);
  CHECK(peeled.rattlers == 27);
  CHECK(std::isnan(peeled.coordination_without_rattlers));
}

TEST_CASE("Rattlers are removed iteratively; plate contacts count once", "[network][structure][rattlers]") {
  SnapshotBuilder b = periodic_cubic_lattice(4, 1.0);
  const auto lone = b.grain(-d, 0, 0);
  b.contact(lone, 1000, 1.0);  // one contact: a rattler
  {
    const ContactGraph graph = build_contact_graph(b.snapshot);
    const Coordination z = coordination_of(graph, 4);
    CHECK(z.free_grains == 65);
    CHECK(z.coordination == Approx((64.0 * 6 + 2) / 65));
    CHECK(z.rattlers == 1);
    CHECK(z.coordination_without_rattlers == 6.0);  // the lattice grain is back to 6
  }
  // A dangling pair: A touches the lattice and B, B only A. With threshold 2, B goes first,
  // then A (left with 1): removal must iterate.
  const auto a = b.grain(0, -d, 0);
  const auto bb = b.grain(0, -2 * d, 0);
  b.contact(a, 1000, 1.0);
  b.contact(bb, a, 1.0);
  const ContactGraph graph = build_contact_graph(b.snapshot);
  const Coordination z2 = coordination_of(graph, 2);
  CHECK(z2.free_grains == 67);
  CHECK(z2.coordination == Approx((64.0 * 6 + 2 + 2 + 2) / 67));  // three contacts more
  CHECK(z2.rattlers == 3);
  CHECK(z2.coordination_without_rattlers == 6.0);
  // Threshold 0: no rattler at all.
  CHECK(coordination_of(graph, 0).coordination_without_rattlers == Approx(z2.coordination));

  // Plate contacts count once per free grain: each free grain of the chain has two contacts.
  const SnapshotBuilder chain = plate_to_plate_chain(false);
  const Coordination zc = coordination_of(build_contact_graph(chain.snapshot), 2);
  CHECK(zc.free_grains == 5);
  CHECK(zc.coordination == Approx((3.0 + 3 + 2 + 1 + 1) / 5));  // f1, f2, f3, s1, s2
  CHECK(zc.rattlers == 2);                                       // s1, s2
  CHECK(zc.coordination_without_rattlers == Approx(2.0));
}

TEST_CASE("A strong chain from plate to plate percolates; with a gap it does not", "[network][structure][strong]") {
  const SnapshotNetwork whole = analyse_snapshot(plate_to_plate_chain(false).snapshot, {});
  CHECK(whole.forces.mean_normal_force == Approx((4 * 3.0 + 2 * 0.5) / 6));
  CHECK(whole.strong.threshold == whole.forces.mean_normal_force);
  CHECK(whole.strong.candidates == 6);
  CHECK(whole.strong.contacts == 4);
  CHECK(whole.strong.grains == 5);
  CHECK(whole.strong.components == 1);
  CHECK(whole.strong.largest_component == 5);
  CHECK(whole.strong.percolates);

  const SnapshotNetwork broken = analyse_snapshot(plate_to_plate_chain(true).snapshot, {});
  CHECK(broken.strong.contacts == 3);
  CHECK(broken.strong.components == 2);     // {bottom, f1, f2} and {f3, top}
  CHECK(broken.strong.largest_component == 3);
  CHECK(!broken.strong.percolates);

  const SnapshotBuilder with = plate_to_plate_chain(false), without = plate_to_plate_chain(true);
  const NetworkSummary both = analyse_snapshots({&with.snapshot, &without.snapshot}, {});
  CHECK(both.percolating_fraction.mean == 0.5);
  CHECK(both.percolating_fraction.error == Approx(0.5));
  CHECK(both.strong_components.mean == 1.5);
}

TEST_CASE("Two strong clusters joined by weak contacts are two components", "[network][structure][strong]") {
  SnapshotBuilder b;
  const auto a1 = b.grain(0, 0, 0), a2 = b.grain(d, 0, 0), a3 = b.grain(0.5 * d, 0.87 * d, 0);
  const auto c1 = b.grain(5 * d, 0, 0), c2 = b.grain(6 * d, 0, 0);
  const auto w = b.grain(3 * d, 0, 0);
  b.contact(a1, a2, 2.0);
  b.contact(a2, a3, 2.0);
  b.contact(a3, a1, 2.0);
  b.contact(c1, c2, 2.0);
  b.contact(w, a2, 0.1);
  b.contact(w, c1, 0.1);
  const ContactGraph graph = build_contact_graph(b.snapshot);
  const StrongNetwork s = strong_network_of(graph, (4 * 2.0 + 2 * 0.1) / 6);
  CHECK(s.contacts == 4);
  CHECK(s.grains == 5);
  CHECK(s.components == 2);
  CHECK(s.largest_component == 3);
  CHECK(!s.percolates);
  // With every contact strong the weak bridge joins them.
  CHECK(strong_network_of(graph, 0.0).components == 1);
}

TEST_CASE("Fabric of aligned contacts: anisotropy 5/2 and the x-z angle", "[network][structure][fabric]") {
  SnapshotBuilder b;
  const double theta = -std::numbers::pi / 6;
  const auto a = b.grain(0, 0, 0);
  const auto c = b.grain(d * std::cos(theta), 0, d * std::sin(theta));
  const auto e = b.grain(2 * d * std::cos(theta), 0, 2 * d * std::sin(theta));
  b.contact(c, a, 1.0);
  b.contact(e, c, 1.0);
  const ContactGraph graph = build_contact_graph(b.snapshot);
  const Fabric f = fabric_of(graph, sampled_contacts(graph, ContactSample::all));
  CHECK(f.eigenvalues[0] == Approx(1.0));
  CHECK(f.eigenvalues[2] == Approx(0.0).margin(1e-12));
  CHECK(f.anisotropy == Approx(2.5));
  CHECK(f.angle_xz == Approx(theta));
  CHECK(f.tensor[0][2] == Approx(std::cos(theta) * std::sin(theta)));

  // Axisymmetric about z with R_zz = 1/3 + 4 a_c/15: contacts along z and in the x-y plane.
  SnapshotBuilder m;
  const auto o = m.grain(0, 0, 0);
  const auto zp = m.grain(0, 0, d), xp = m.grain(d, 0, 0), yp = m.grain(0, d, 0);
  m.contact(zp, o, 1.0);
  m.contact(zp, o, 1.0, {0, 0, d});
  m.contact(xp, o, 1.0);
  m.contact(yp, o, 1.0);
  const ContactGraph g2 = build_contact_graph(m.snapshot);
  const Fabric f2 = fabric_of(g2, sampled_contacts(g2, ContactSample::all));
  // R = diag(1/4, 1/4, 1/2): R_zz - R_xx = 1/4 = (2/5) a_c.
  CHECK(f2.anisotropy == Approx(2.5 * 0.25));
  CHECK(f2.angle_xz == Approx(std::numbers::pi / 2));
}
