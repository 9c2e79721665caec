// Engine invariants on dense packings: momentum and energy conservation, contact history
// across rebuild and re-sort, determinism and thread independence (hard cases of SPEC §8:
// tests/hard_cases/).
#include <omp.h>

#include <catch2/catch.hpp>
#include <map>

#include "core/soft_sphere_engine.hpp"
#include "support/dense_box.hpp"

using namespace granrheo;
using namespace granrheo::contact;
using core::Vec3;

namespace {

template <class Law = CoulombFriction>
FrictionalModel<Law> frictional(const Material& m, double dt, Law law = CoulombFriction(0.5)) {
  return make_frictional_model(m, law, dt);
}

core::EngineOptions options(double dt, int resort = 20) {
  return {.time_step = dt, .skin = 1e-4, .resort_every_builds = resort};
}

double momentum_scale(const core::Particles& p) {
  double s = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) s += p.mass[i] * norm(p.velocity[i]);
  return s;
}

struct ThreadCount {
  int saved = omp_get_max_threads();
  explicit ThreadCount(int n) { omp_set_num_threads(n); }
  ~ThreadCount() { omp_set_num_threads(saved); }
};

}  // namespace

TEST_CASE("Linear momentum is conserved to round-off in a dense periodic box with friction",
          "[core][engine][conservation]") {
  auto b = testing::make_dense_box(1000, 0.58, 0.5, 100.0);
  Material m;
  m.restitution = 0.9;  // keeps the packing agitated for the whole run
  core::SoftSphereEngine engine(b.particles, b.box, frictional(m, b.dt), options(b.dt));
  const Vec3 p0 = engine.particles().linear_momentum();
  const double scale = momentum_scale(engine.particles());
  engine.run(10000);
  const Vec3 p1 = engine.particles().linear_momentum();
  INFO("momentum change / sum m|v| = " << norm(p1 - p0) / scale << ", contacts "
                                       << engine.stats().contacts << ", builds "
                                       << engine.list_builds());
  // Each pair force enters with both signs; the residual is summation round-off,
  // ~ eps * sqrt(steps) relative to the momentum scale.
  CHECK(norm(p1 - p0) < 1e-12 * scale);
  CHECK(engine.stats().contacts > 50);  // an agitated dense gas: many brief collisions
}

TEST_CASE("Angular momentum (orbital plus spin) is conserved in a free dense cluster",
          "[core][engine][conservation]") {
  // Orbital angular momentum is not an invariant of a periodic box, so this uses a cluster
  // with no periodic face (it expands freely; no walls act).
  auto b = testing::make_dense_box(1000, 0.5, 0.5, 100.0, 9, {false, false, false});
  core::SoftSphereEngine engine(b.particles, b.box, frictional(Material{}, b.dt), options(b.dt));
  const std::array<double, 3> no_images{0, 0, 0};
  const Vec3 c = (1.0 / 1000.0) * Vec3{} + 0.5 * (b.box.lo() + b.box.hi());
  for (auto& x : engine.particles().position) x -= c;  // origin at the centre
  engine.rebuild(false);
  const Vec3 L0 = engine.particles().angular_momentum(no_images);
  double scale = 0.0;
  const auto& p = engine.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    scale += p.mass[i] * norm(cross(p.position[i], p.velocity[i])) +
             0.4 * p.mass[i] * p.radius[i] * p.radius[i] * norm(p.angular_velocity[i]);
  engine.run(10000);
  const Vec3 L1 = engine.particles().angular_momentum(no_images);
  INFO("|L1 - L0| / scale = " << norm(L1 - L0) / scale);
  CHECK(norm(L1 - L0) < 1e-12 * scale);
}

TEST_CASE("Energy is conserved for elastic frictionless grains", "[core][engine][conservation]") {
  auto b = testing::make_dense_box(300, 0.55, 0.5, 0.0, 13);
  Material m;
  m.restitution = 1.0;
  const FrictionlessModel model = make_frictionless_model(m);
  // A quarter of the SPEC step: the drift falls as ~dt^3, the non-smooth onset of Hertz
  // contacts being its source, and depends on the packing (one packing: 2.5e-4 at dt, 3.9e-5
  // at dt/2, 1.6e-6 at dt/4; another 1.1e-4 at dt/2), so dt/4 keeps it well below 1e-4.
  core::SoftSphereEngine engine(b.particles, b.box, model, options(0.25 * b.dt));
  auto energy = [&] { return engine.particles().kinetic_energy() + engine.elastic_energy(); };
  // Velocity-Verlet is symplectic: the energy error oscillates (O(dt^2) while grains are in
  // contact) without drifting. Drift = change of the energy averaged over 10^4-step windows.
  const double e0 = energy();
  std::vector<double> samples;
  for (int k = 0; k < 1000; ++k) {
    engine.run(100);
    samples.push_back(energy());
  }
  auto window_mean = [&](std::size_t from) {
    double s = 0.0;
    for (std::size_t k = from; k < from + 100; ++k) s += samples[k];
    return s / 100.0;
  };
  const double drift = std::abs(window_mean(900) - window_mean(0)) / e0;
  double fluctuation = 0.0;
  for (double e : samples) fluctuation = std::max(fluctuation, std::abs(e / e0 - 1.0));
  INFO("energy drift over 1e5 steps: " << drift << ", largest excursion " << fluctuation
                                      << ", contacts " << engine.stats().contacts);
  CHECK(drift < 1e-4);
  CHECK(fluctuation < 2e-3);
  CHECK(engine.stats().contacts > 50);
}

TEST_CASE("Contact history survives list rebuilds and spatial re-sorting", "[core][engine][history]") {
  auto b = testing::make_dense_box(1500, 0.6, 0.2, 50.0, 21);
  // No re-sort at start: ids are scattered in memory, so the re-sort below moves every pair.
  core::SoftSphereEngine engine(b.particles, b.box, frictional(Material{}, b.dt, CoulombFriction(1.0)),
                                options(b.dt, 0));
  engine.run(300);
  auto& p = engine.particles();
  for (std::size_t i = 0; i < p.size(); ++i) p.velocity[i] = p.angular_velocity[i] = {};
  engine.rebuild(false);  // forces at rest: springs no longer change

  auto springs = [&] {
    std::map<std::pair<std::uint32_t, std::uint32_t>, Vec3> out;
    const auto& h = engine.neighbor_list().history_values();
    engine.for_each_overlap([&](std::size_t i, std::size_t j, std::size_t k, const core::PairInput&) {
      const bool flip = p.id[i] > p.id[j];
      out[{std::min(p.id[i], p.id[j]), std::max(p.id[i], p.id[j])}] = flip ? -h[k].xi : h[k].xi;
    });
    return out;
  };
  auto forces = [&] {
    std::vector<Vec3> f(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) f[p.id[i]] = p.force[i];
    return f;
  };
  const auto before = springs();
  const auto f_before = forces();
  std::size_t nonzero = 0;
  for (const auto& [key, xi] : before) nonzero += norm(xi) > 0.0;
  REQUIRE(nonzero > 500);

  engine.rebuild(true);   // re-sort: rows and orientation of most pairs change
  engine.rebuild(false);  // and a plain rebuild
  const auto after = springs();
  REQUIRE(after.size() == before.size());
  // Each force evaluation re-projects the spring onto the tangent plane, which changes it at
  // round-off level only (the grains are at rest).
  std::size_t same = 0;
  double worst_spring = 0.0;
  for (const auto& [key, xi] : before) {
    same += norm(after.at(key) - xi) <= 1e-13 * norm(xi);
    if (norm(xi) > 0.0) worst_spring = std::max(worst_spring, norm(after.at(key) - xi) / norm(xi));
  }
  INFO("largest relative change of a spring: " << worst_spring);
  CHECK(same == before.size());
  const auto f_after = forces();
  double worst = 0.0, scale = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    worst = std::max(worst, norm(f_after[i] - f_before[i]));
    scale = std::max(scale, norm(f_before[i]));
  }
  INFO("largest change of a force " << worst << " N, largest force " << scale << " N");
  CHECK(worst <= 1e-13 * scale);  // only the summation order changed
}

TEST_CASE("Same seed and thread count give a bit-identical trajectory; 1 and 2 threads agree",
          "[core][engine][determinism]") {
  auto run = [](int threads, int steps) {
    ThreadCount tc(threads);
    auto b = testing::make_dense_box(1000, 0.6, 0.5, 0.0, 5);
    core::SoftSphereEngine engine(b.particles, b.box, frictional(Material{}, b.dt), options(b.dt));
    engine.run(steps);
    std::vector<Vec3> x(engine.particles().size());
    for (std::size_t i = 0; i < x.size(); ++i)
      x[engine.particles().id[i]] = engine.particles().position[i];
    return x;
  };
  const auto a = run(2, 400), b = run(2, 400);
  bool identical = true;
  for (std::size_t i = 0; i < a.size(); ++i) identical &= a[i].x == b[i].x && a[i].y == b[i].y && a[i].z == b[i].z;
  CHECK(identical);
  const auto c = run(1, 50), e = run(2, 50);
  double worst = 0.0;
  for (std::size_t i = 0; i < c.size(); ++i) worst = std::max(worst, norm(c[i] - e[i]));
  INFO("max |x(1 thread) - x(2 threads)| after 50 steps: " << worst << " m");
  CHECK(worst < 1e-12);  // round-off in force summation, amplified by a few collisions
  // More blocks than cores: a block's grains take reactions from one or two earlier blocks
  // (and across the periodic faces), added by their owner after the barrier in thread order;
  // a lost, doubled or racing reaction would break the agreement or the repetition.
  for (int threads : {3, 4}) {
    const auto m = run(threads, 50), again = run(threads, 50);
    double off = 0.0;
    bool repeated = true;
    for (std::size_t i = 0; i < c.size(); ++i) {
      off = std::max(off, norm(c[i] - m[i]));
      repeated &= m[i].x == again[i].x && m[i].y == again[i].y && m[i].z == again[i].z;
    }
    INFO(threads << " threads: max |x(1 thread) - x| after 50 steps: " << off << " m");
    CHECK(off < 1e-12);
    CHECK(repeated);
  }
}

TEST_CASE("The force loop's partner prefetches never change the trajectory", "[core][engine][prefetch]") {
  // On by default only where the state outgrows the L3 (~1e5 grains); forced on here for a
  // small dense box with friction and spins, on 1 and 2 threads (prefetches across the
  // blocks' ends), and switched between steps: the same bits as without.
  using core::Prefetch;
  auto run = [](int threads, Prefetch first, Prefetch then) {
    ThreadCount tc(threads);
    auto b = testing::make_dense_box(1000, 0.6, 0.5, 0.0, 6);
    core::EngineOptions o = options(b.dt);
    o.prefetch = first;
    core::SoftSphereEngine engine(b.particles, b.box, frictional(Material{}, b.dt), o);
    CHECK(engine.prefetches_partners() == (first == Prefetch::always));
    engine.run(150);
    engine.set_prefetch(then);
    engine.run(150);
    std::vector<Vec3> x(engine.particles().size()), w(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      x[engine.particles().id[i]] = engine.particles().position[i];
      w[engine.particles().id[i]] = engine.particles().angular_velocity[i];
    }
    return std::pair{x, w};
  };
  for (int threads : {1, 2}) {
    INFO(threads << " threads");
    const auto off = run(threads, Prefetch::never, Prefetch::never);
    for (const auto& on : {run(threads, Prefetch::always, Prefetch::always), run(threads, Prefetch::always, Prefetch::never),
                           run(threads, Prefetch::never, Prefetch::always)}) {
      bool identical = true;
      for (std::size_t i = 0; i < off.first.size(); ++i)
        for (int c = 0; c < 3; ++c) identical &= on.first[i][c] == off.first[i][c] && on.second[i][c] == off.second[i][c];
      CHECK(identical);
    }
  }
  // Automatic: a thousand grains sit in any L3.
  auto b = testing::make_dense_box(1000, 0.6, 0.5, 0.0, 6);
  core::SoftSphereEngine engine(b.particles, b.box, frictional(Material{}, b.dt), options(b.dt));
  CHECK(!engine.prefetches_partners());
}

TEST_CASE("The affine rebuild test never misses a contact of a sheared packing", "[core][engine][list]") {
  // Grains carried by a strong shear v_x = gdot (z - z0) plus fluctuations, in a box open
  // along z: with the affine flow declared, every overlapping pair found by brute force must
  // be in the list at every step, and the list is rebuilt less often than without it.
  auto count_builds = [](bool affine) {
    auto b = granrheo::testing::make_dense_box(400, 0.55, 0.3, 0.0, 5, {true, true, false});
    const double gdot = 400.0, z0 = 0.5 * b.box.length(2);  // [1/s]: ~ 1 m/s across the box
    for (std::size_t i = 0; i < b.particles.size(); ++i)
      b.particles.velocity[i].x += gdot * (b.particles.position[i].z - z0);
    const auto model = granrheo::contact::make_frictionless_model(granrheo::contact::Material{});
    granrheo::core::SoftSphereEngine engine(b.particles, b.box, model, {.time_step = b.dt, .skin = 1e-4});
    if (affine) engine.set_affine_flow(gdot, z0);
    const auto& p = engine.particles();
    std::size_t mismatches = 0;
    for (int s = 0; s < 400; ++s) {
      engine.step();
      std::size_t touching = 0;
      for (std::size_t i = 0; i < p.size(); ++i)
        for (std::size_t j = i + 1; j < p.size(); ++j) {
          const auto d = b.box.minimum_image_any(p.position[i] - p.position[j]);
          touching += norm(d) < p.radius[i] + p.radius[j];
        }
      mismatches += touching != engine.stats().contacts;
    }
    CHECK(mismatches == 0);
    return engine.list_builds();
  };
  const std::size_t with = count_builds(true), without = count_builds(false);
  INFO("list builds: " << with << " with the affine test, " << without << " without");
  CHECK(with < without);
}
