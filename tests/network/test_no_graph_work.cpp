// "Simulate only what the scene calls for": a run, even one that stores contact snapshots,
// builds no contact graph; the network analysis builds one per snapshot it is asked about.
#include <catch2/catch.hpp>

#include "network/contact_graph.hpp"
#include "network/network_summary.hpp"
#include "rheometer/scene.hpp"
#include "rheometer/shear_run.hpp"

TEST_CASE("a run builds no contact graph; the analysis one per snapshot", "[network]") {
  using namespace granrheo;
  const rheometer::Scene scene = rheometer::parse_scene(
      "preset = \"quick\"\n[run]\nstrain = 0.6\ntransient_strain = 0.1\nprogress_seconds = 0.0\n"
      "[output]\nsnapshot_strain = 0.2\nsnapshot_contacts = true\n",
      "test scene");
  const std::uint64_t before = network::contact_graphs_built();
  const rheometer::RunOutcome run = rheometer::run_shear_cell(scene);
  CHECK(network::contact_graphs_built() == before);
  REQUIRE(run.record.snapshots.size() >= 2);
  std::vector<const rheometer::Snapshot*> snapshots;
  for (const auto& s : run.record.snapshots) snapshots.push_back(&s);
  const network::NetworkSummary summary = network::analyse_snapshots(snapshots, {});
  CHECK(network::contact_graphs_built() == before + snapshots.size());
  CHECK(summary.coordination.mean > 2.0);  // a dense sheared packing
}
