#include "apps/bench/rigid_bench.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <vector>

#include "apps/bench/prefetch_ab.hpp"
#include "contact/rough_collision.hpp"
#include "core/event_driven_engine.hpp"
#include "core/hard_sphere_gas.hpp"

namespace granrheo::apps {

namespace {

struct RigidBenchOptions {
  std::vector<int> lattice_cells{10, 30};  // fcc cells per side: 4 n^3 grains (4000, 108000)
  double volume_fraction = 0.3;
  double collisions_per_grain = 100.0;     // measured, after 20 per grain of melting
  double restitution = 1.0;
  double mu = 0.0;                         // 0: smooth spheres; > 0: Walton's rule with rotation
  double tangential_restitution = 0.0;
  double shell = 0.0;                      // [largest diameters] neighbour-list shell; 0: the engine's choice
  int repeat = 3;
  core::Prefetch prefetch = core::Prefetch::automatic;
  bool prefetch_ab = false;                // also: prefetches on against off, alternated inside one process
};

struct Measurement {
  double collisions_per_second = 0.0;
  double rebuilds_per_collision = 0.0;   ///< neighbour-list rebuilds per collision
  double invalid_per_collision = 0.0;    ///< stale predictions popped per collision
  double shell = 0.0;                    ///< [largest diameters] the shell in use
  PrefetchComparison prefetch;           ///< with --prefetch-ab
};

Measurement measure(const RigidBenchOptions& o, int n, std::uint64_t seed) {
  core::HardSphereGas gas = core::make_hard_sphere_gas(n, o.volume_fraction, seed);
  std::unique_ptr<contact::RoughCollision> rule;
  if (o.mu > 0.0)
    rule = std::make_unique<contact::RoughCollision>(
        contact::RoughCollisionParams{.restitution = o.restitution, .tangential_restitution = o.tangential_restitution},
        contact::CoulombFriction(o.mu));
  else
    rule = std::make_unique<contact::RoughCollision>(
        contact::RoughCollisionParams{.restitution = o.restitution, .tangential_restitution = -1.0},
        contact::SmoothSurface{});
  core::EventDrivenEngine engine(gas.particles, gas.box, *rule, {.shell = o.shell, .prefetch = o.prefetch});
  const auto grains = static_cast<double>(gas.particles.size());
  engine.run_collisions(static_cast<std::uint64_t>(20.0 * grains));
  PrefetchComparison prefetch;
  if (o.prefetch_ab) {
    prefetch = compare_prefetch([&](core::Prefetch p) { engine.set_prefetch(p); },
                                [&] { engine.run_collisions(static_cast<std::uint64_t>(grains)); });
    engine.set_prefetch(o.prefetch);
  }
  const core::EventDrivenStats s0 = engine.stats();
  const auto t0 = std::chrono::steady_clock::now();
  engine.run_collisions(static_cast<std::uint64_t>(o.collisions_per_grain * grains));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const core::EventDrivenStats& s1 = engine.stats();
  const auto collisions = static_cast<double>(s1.collisions - s0.collisions);
  return {collisions / wall, static_cast<double>(s1.list_rebuilds - s0.list_rebuilds) / collisions,
          static_cast<double>(s1.invalid_events - s0.invalid_events) / collisions, engine.list_shell(), prefetch};
}

int run(const RigidBenchOptions& o) {
  std::cout << "# event-driven engine, hard-sphere gas at phi = " << o.volume_fraction
            << ", e = " << o.restitution << ", " << (o.mu > 0.0 ? "rough (Walton, mu = " + std::to_string(o.mu) + ")" : std::string("smooth"))
            << ", one core, median of " << o.repeat << "\n";
  for (int n : o.lattice_cells) {
    std::vector<double> rates;
    Measurement last;
    for (int k = 0; k < o.repeat; ++k) {
      last = measure(o, n, 7 + k);
      rates.push_back(last.collisions_per_second);
    }
    std::sort(rates.begin(), rates.end());
    std::cout << "bench-rigid grains=" << 4 * n * n * n << " collisions_per_second=" << rates[rates.size() / 2]
              << " min=" << rates.front() << " max=" << rates.back()
              << " shell=" << last.shell << " rebuilds_per_collision=" << last.rebuilds_per_collision
              << " invalid_per_collision=" << last.invalid_per_collision << "\n";
    if (o.prefetch_ab)
      std::cout << "bench-rigid-prefetch grains=" << 4 * n * n * n << describe(last.prefetch)
                << " (20 pairs of 1 collision per grain each, alternated in one process; last repeat)\n";
  }
  return 0;
}

}  // namespace

void add_rigid_bench_command(CLI::App& app) {
  auto opt = std::make_shared<RigidBenchOptions>();
  CLI::App* cmd = app.add_subcommand("bench-rigid", "collisions per second of the event-driven engine on a hard-sphere gas");
  cmd->add_option("--cells", opt->lattice_cells, "fcc cells per side (4 n^3 grains), e.g. 10,30")
      ->delimiter(',')->check(CLI::Range(2, 200));
  cmd->add_option("--phi", opt->volume_fraction, "volume fraction")->check(CLI::Range(0.01, 0.5));
  cmd->add_option("--collisions", opt->collisions_per_grain, "collisions per grain measured")->check(CLI::PositiveNumber);
  cmd->add_option("--restitution", opt->restitution, "[-] e")->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--mu", opt->mu, "[-] Coulomb friction (0: smooth spheres)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--tangential-restitution", opt->tangential_restitution, "[-] beta0")->check(CLI::Range(-1.0, 1.0));
  cmd->add_option("--shell", opt->shell, "[largest diameters] neighbour-list shell (0: the engine's choice from phi)")
      ->check(CLI::Range(0.0, 2.0));
  cmd->add_option("--repeat", opt->repeat, "measurements per size (median reported)")->check(CLI::Range(1, 100));
  add_prefetch_option(cmd, opt->prefetch, "where the grain states outgrow the L2");
  cmd->add_flag("--prefetch-ab", opt->prefetch_ab,
                "also compare prefetches on and off inside one process (20 alternated pairs after the melt)");
  cmd->callback([opt]() { throw CLI::RuntimeError(run(*opt)); });
}

}  // namespace granrheo::apps
