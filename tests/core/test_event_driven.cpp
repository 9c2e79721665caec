// The event-driven engine (SPEC §7): the queue against a brute-force search for the next
// event, delayed states, the elastic hard-sphere gas against Carnahan-Starling and Enskog,
// energy conservation, Haff's law of homogeneous cooling (hard cases: tests/hard_cases/).
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <random>

#include "contact/rough_collision.hpp"
#include "core/errors.hpp"
#include "core/event_driven_engine.hpp"
#include "core/hard_sphere_gas.hpp"
#include "support/random_grains.hpp"

using namespace granrheo;
using core::Vec3;

using testing::random_grains;
using testing::smooth;

TEST_CASE("The event queue gives the brute-force next event, with list rebuilds",
          "[core][event_driven][queue]") {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const core::Box box({0, 0, 0}, {6.0, 7.0, 5.5}, {true, true, true});
    core::Particles p = random_grains(box, 60, seed, seed == 3 ? 8 : 0);
    contact::RoughCollision rule({.restitution = 0.7, .tangential_restitution = 0.3},
                                 contact::CoulombFriction(0.4));
    core::EventDrivenEngine engine(p, box, rule);
    int collisions = 0, rebuilds = 0;
    for (int event = 0; event < 3000; ++event) {
      const auto brute = engine.brute_force_next_event();
      const auto queued = engine.queued_next_event();
      INFO("seed " << seed << ", event " << event << ": brute " << brute.time << " (" << brute.i
                   << ", " << brute.j << "), queue " << queued.time << " (" << queued.i << ", "
                   << queued.j << ")");
      REQUIRE(queued.time == Approx(brute.time).epsilon(1e-9).margin(1e-12));
      // Ties (two list events at once) may come in either order; a collision must match.
      if (brute.j >= 0 && std::abs(queued.time - brute.time) > 1e-9) {
        REQUIRE(queued.i == brute.i);
        REQUIRE(queued.j == brute.j);
      }
      (queued.j >= 0 ? collisions : rebuilds)++;
      // Delayed states: a grain outside the event keeps its stored state exactly.
      std::vector<Vec3> before, velocity;
      std::vector<double> time;
      for (std::uint32_t k = 0; k < p.size(); ++k) {
        before.push_back(engine.stored_position(k));
        velocity.push_back(engine.stored_velocity(k));
        time.push_back(engine.stored_time(k));
      }
      engine.process_one();
      for (std::uint32_t k = 0; k < p.size(); ++k) {
        if (static_cast<std::int64_t>(k) == queued.i || static_cast<std::int64_t>(k) == queued.j) continue;
        REQUIRE(engine.stored_position(k).x == before[k].x);
        REQUIRE(engine.stored_position(k).y == before[k].y);
        REQUIRE(engine.stored_position(k).z == before[k].z);
        REQUIRE(engine.stored_velocity(k).x == velocity[k].x);
        REQUIRE(engine.stored_time(k) == time[k]);
      }
    }
    CHECK(collisions > 300);
    CHECK(rebuilds > 300);
  }
}

TEST_CASE("The neighbour-list shell: the choice from the volume fraction, or the one given",
          "[core][event_driven][list]") {
  // A dilute gas wants a wide shell, a dense flow a thin one: never wider at a higher phi.
  double previous = core::auto_list_shell(0.0);
  for (double phi = 0.0; phi <= 0.75; phi += 0.01) {
    const double s = core::auto_list_shell(phi);
    CHECK(s <= previous);
    CHECK(s >= 0.5);
    CHECK(s <= 1.2);
    previous = s;
  }
  CHECK(core::auto_list_shell(0.1) > core::auto_list_shell(0.5));
  contact::RoughCollision rule({.restitution = 1.0, .tangential_restitution = -1.0}, contact::SmoothSurface{});
  for (double phi : {0.1, 0.3, 0.45}) {
    // A periodic gas occupies its whole box: the fraction is the gas's own.
    core::HardSphereGas gas = core::make_hard_sphere_gas(4, phi);
    core::EventDrivenEngine automatic(gas.particles, gas.box, rule);
    CHECK(automatic.list_shell() == Approx(core::auto_list_shell(phi)).epsilon(1e-9));
    core::EventDrivenEngine given(gas.particles, gas.box, rule, {.shell = 0.55});
    CHECK(given.list_shell() == 0.55);
  }
  core::HardSphereGas gas = core::make_hard_sphere_gas(4, 0.3);
  CHECK_THROWS_WITH(core::EventDrivenEngine(gas.particles, gas.box, rule, {.shell = -0.1}),
                    Catch::Contains("neighbour-list shell = -0.1") && Catch::Contains("allowed a finite value > 0"));
}

TEST_CASE("Prefetches never change the trajectory (on for every size against off)",
          "[core][event_driven][prefetch]") {
  // The prefetch path runs by default only where the grain states outgrow the L2 (some 16,000
  // grains); forced on here for small scenes: frozen grains and rough collisions, a
  // Lees-Edwards gas (its tick shares the queue), a smooth gas. Same events, same bits.
  using Prefetch = core::EventDrivenOptions::Prefetch;
  contact::RoughCollision rough({.restitution = 0.7, .tangential_restitution = 0.3}, contact::CoulombFriction(0.4));
  const auto elastic = smooth(1.0);
  struct Scene {
    core::Particles particles;
    core::Box box;
    const contact::RoughCollision* rule;
    core::EventDrivenOptions options;
  };
  const core::Box walled({0, 0, 0}, {6.0, 7.0, 5.5}, {true, true, true});
  core::HardSphereGas sheared = core::make_hard_sphere_gas(5, 0.3, 3), gas = core::make_hard_sphere_gas(5, 0.3, 4);
  std::vector<Scene> scenes{{random_grains(walled, 60, 3, 8), walled, &rough, {}},
                            {sheared.particles, sheared.box, &elastic, {.shear_velocity = 2.0}},
                            {gas.particles, gas.box, &elastic, {}}};
  for (std::size_t k = 0; k < scenes.size(); ++k) {
    INFO("scene " << k);
    core::Particles on = scenes[k].particles, off = scenes[k].particles;
    core::EventDrivenOptions with = scenes[k].options, without = scenes[k].options;
    with.prefetch = Prefetch::always;
    without.prefetch = Prefetch::never;
    core::EventDrivenEngine a(on, scenes[k].box, *scenes[k].rule, with), b(off, scenes[k].box, *scenes[k].rule, without);
    for (int event = 0; event < 20000; ++event) {
      REQUIRE(a.process_one());
      REQUIRE(b.process_one());
    }
    a.synchronize();
    b.synchronize();
    CHECK(a.stats().collisions == b.stats().collisions);
    CHECK(a.stats().list_rebuilds == b.stats().list_rebuilds);
    CHECK(a.stats().collisions > 900);
    CHECK(a.elapsed() == b.elapsed());
    for (std::size_t i = 0; i < on.size(); ++i) {
      INFO("grain " << i);
      for (int c = 0; c < 3; ++c) {
        REQUIRE(on.position[i][c] == off.position[i][c]);
        REQUIRE(on.velocity[i][c] == off.velocity[i][c]);
        REQUIRE(on.angular_velocity[i][c] == off.angular_velocity[i][c]);
      }
    }
  }
}

TEST_CASE("Elastic hard-sphere gas: Carnahan-Starling pressure, Enskog collision frequency, "
          "energy conserved",
          "[core][event_driven][gas]") {
  const auto rule = smooth(1.0);
  for (double phi : {0.1, 0.2, 0.3, 0.4}) {
    auto gas = core::make_hard_sphere_gas(10, phi);  // 4000 grains
    core::Particles& p = gas.particles;
    const double n = gas.number_density, volume = gas.box.volume();
    const double e0 = p.kinetic_energy();
    core::EventDrivenEngine engine(p, gas.box, rule, {.record_collisions = true});
    engine.run_collisions(40 * p.size());  // melts the lattice
    engine.synchronize();
    engine.take_collisions();
    const double t0 = engine.elapsed();
    const std::uint64_t c0 = engine.stats().collisions;
    double virial = 0.0;  // sum of r_ij . J_ij
    for (int chunk = 0; chunk < 20; ++chunk) {
      engine.run_collisions(10 * p.size());
      for (const auto& c : engine.take_collisions()) virial += dot(c.branch, c.impulse);
    }
    engine.synchronize();
    const double span = engine.elapsed() - t0;
    const double kt = core::temperature(p);
    const double pressure = n * kt + virial / (3.0 * volume * span);
    const double g = core::carnahan_starling_contact(phi);
    const double cs = n * kt * (1.0 + 4.0 * phi * g);  // = n kT (1+phi+phi^2-phi^3)/(1-phi)^3
    const double frequency = 2.0 * static_cast<double>(engine.stats().collisions - c0) / (p.size() * span);
    const double enskog = 4.0 * n * g * std::sqrt(std::numbers::pi * kt);  // sigma = m = 1
    INFO("phi = " << phi << ": P/(n kT) = " << pressure / (n * kt) << " (CS " << cs / (n * kt)
                  << "), collision frequency " << frequency << " (Enskog " << enskog
                  << "), energy drift " << p.kinetic_energy() / e0 - 1.0);
    WARN("phi = " << phi << ": P/P_CS - 1 = " << pressure / cs - 1.0 << ", omega/omega_Enskog - 1 = "
                  << frequency / enskog - 1.0 << ", energy drift " << p.kinetic_energy() / e0 - 1.0);
    CHECK(std::abs(pressure / cs - 1.0) < 0.01);
    CHECK(std::abs(frequency / enskog - 1.0) < 0.02);
    CHECK(std::abs(p.kinetic_energy() / e0 - 1.0) < 1e-12);
    CHECK(engine.stats().energy_lost == Approx(0.0).margin(1e-9 * e0));
  }
}

TEST_CASE("Homogeneous cooling at e = 0.9, phi = 0.1 follows Haff's law over a tenfold drop of T",
          "[core][event_driven][cooling]") {
  auto gas = core::make_hard_sphere_gas(8, 0.1);  // 2048 grains, box 22 d: below clustering
  core::Particles& p = gas.particles;
  {
    const auto elastic = smooth(1.0);
    core::EventDrivenEngine melt(p, gas.box, elastic);
    melt.run_collisions(30 * p.size());
    melt.synchronize();
  }
  const double e = 0.9, t0 = core::temperature(p);
  const auto rule = smooth(e);
  core::EventDrivenEngine engine(p, gas.box, rule);
  // dT/dt = -(1 - e^2) omega T / 3 with omega = omega_0 sqrt(T/T0):
  // T(t) = T0 / (1 + t/tau)^2, 1/tau = (1 - e^2) omega_0 / 6 (Haff 1983).
  const double omega0 = 4.0 * gas.number_density * core::carnahan_starling_contact(0.1) *
                        std::sqrt(std::numbers::pi * t0);
  const double tau = 6.0 / ((1.0 - e * e) * omega0);
  for (double ratio : {1.5, 2.0, 3.0, 5.0, 7.0, 10.0}) {
    const double t = tau * (std::sqrt(ratio) - 1.0);
    engine.advance_to(t - engine.elapsed());
    engine.synchronize();
    const double haff = t0 / ratio, measured = core::temperature(p);
    INFO("T0/T = " << ratio << ": measured T/T_Haff = " << measured / haff);
    WARN("T0/T = " << ratio << ": T/T_Haff - 1 = " << measured / haff - 1.0);
    // 2048 grains: T, a mean over 3N velocity components, fluctuates by sqrt(2 / 3N) = 1.8%
    // per realization; the band is three of those. (Two builds of the same code, native and
    // not, gave realizations 2.3% and 4.1% off at T0/T = 7: a 3% band failed one of them.)
    CHECK(std::abs(measured / haff - 1.0) < 3.0 * std::sqrt(2.0 / (3.0 * static_cast<double>(p.size()))));
  }
}

TEST_CASE("Lees-Edwards images: the queue against brute force, peculiar momentum kept",
          "[core][event_driven][lees_edwards]") {
  // Random polydisperse grains, the +z image sliding at U = 3 (grain speeds ~0.3) from an
  // offset of 1.3: every event the queue gives is the earliest over all 27 image boxes, and
  // sum m (v_x - gamma_dot z) stays constant (the total z momentum being zero).
  const core::Box box({0, 0, 0}, {8.0, 7.0, 6.0}, {true, true, true});
  const double offset0 = 1.3;
  // Random grains, less those that overlap another across the z faces once the +z image is
  // slid by the offset (hard spheres must start apart).
  core::Particles p;
  {
    const core::Particles all = random_grains(box, 150, 5, 0);
    for (std::size_t i = 0; i < all.size(); ++i) {
      bool apart = true;
      for (std::size_t j = 0; j < p.size() && apart; ++j)
        for (int m = -1; m <= 1; ++m) {
          Vec3 d = all.position[i] - p.position[j] - Vec3{m * offset0, 0.0, m * box.length(2)};
          d.x -= box.length(0) * std::round(d.x / box.length(0));
          d.y -= box.length(1) * std::round(d.y / box.length(1));
          apart = apart && norm(d) > all.radius[i] + p.radius[j];
        }
      if (apart) p.add(all.position[i], all.radius[i], 1000.0, all.velocity[i], all.angular_velocity[i]);
    }
  }
  REQUIRE(p.size() > 140);
  Vec3 mean{};
  double mass = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k) mean += p.mass[k] * p.velocity[k], mass += p.mass[k];
  for (auto& v : p.velocity) v -= (1.0 / mass) * mean;
  const double u = 3.0, rate = u / 6.0;
  const auto rule = smooth(0.9);
  core::EventDrivenEngine engine(p, box, rule, {.shear_velocity = u, .shear_offset = offset0});
  auto peculiar_momentum = [&] {
    engine.synchronize();
    double px = 0.0;
    for (std::size_t k = 0; k < p.size(); ++k) px += p.mass[k] * (p.velocity[k].x - rate * p.position[k].z);
    return px;
  };
  const double px0 = peculiar_momentum();
  for (int round = 0; round < 200; ++round) {
    const auto brute = engine.brute_force_next_event();
    const auto queued = engine.queued_next_event();
    INFO("round " << round << ": brute " << brute.time << " (" << brute.i << ", " << brute.j << "), queue "
                  << queued.time << " (" << queued.i << ", " << queued.j << ")");
    REQUIRE(queued.time == Approx(brute.time).epsilon(1e-9));
    if (brute.j >= 0) CHECK(queued.j == brute.j);
    for (int step = 0; step < 30; ++step) REQUIRE(engine.process_one());
  }
  const double px1 = peculiar_momentum();
  CHECK(std::abs(px1 - px0) < 1e-10 * mass * u);
  CHECK(engine.stats().collisions > 1000);
  // No overlaps, measured with the Lees-Edwards images.
  const double offset = engine.shear_offset();
  double worst = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j)
      for (int m = -1; m <= 1; ++m) {
        Vec3 d = p.position[i] - p.position[j] - Vec3{m * offset, 0.0, m * box.length(2)};
        d.x -= box.length(0) * std::round(d.x / box.length(0));
        d.y -= box.length(1) * std::round(d.y / box.length(1));
        worst = std::max(worst, p.radius[i] + p.radius[j] - norm(d));
      }
  CHECK(worst < 1e-12);
}

TEST_CASE("Lees-Edwards shear of inelastic hard spheres: linear profile, heating = dissipation",
          "[core][event_driven][lees_edwards]") {
  // Uniform shear flow without walls (e = 0.9, smooth, phi = 0.2, 864 grains): the mean
  // velocity follows gamma_dot z, and in the steady state the viscous heating -Pi_xz gamma_dot V
  // equals the collisional dissipation sum J_n^2 (1 - e) / (2 m* (1 + e)).
  core::HardSphereGas gas = core::make_hard_sphere_gas(6, 0.2);
  core::Particles& p = gas.particles;
  const core::Box& box = gas.box;
  const double lz = box.length(2), rate = 0.5, e = 0.9;
  for (auto& v : p.velocity) v *= 0.2;
  const auto rule = smooth(e);
  core::EventDrivenEngine engine(p, box, rule, {.record_collisions = true, .shear_velocity = rate * lz});
  engine.advance_to(60.0 / rate);  // 60 strain of transient
  engine.synchronize();
  engine.take_collisions();
  const int bins = 6, samples = 400;
  std::vector<double> vx(bins, 0.0), count(bins, 0.0);
  double kinetic_xz = 0.0, dissipated = 0.0, collisional_xz = 0.0;
  const double window = 0.25 / rate;  // strain 0.25 between samples
  for (int s = 0; s < samples; ++s) {
    engine.advance_to(window);
    engine.synchronize();
    for (std::size_t k = 0; k < p.size(); ++k) {
      const double z = p.position[k].z - box.lo().z;
      const int b = std::min(bins - 1, static_cast<int>(z / lz * bins));
      vx[b] += p.velocity[k].x;
      count[b] += 1.0;
      kinetic_xz += p.mass[k] * (p.velocity[k].x - rate * (z - 0.5 * lz)) * p.velocity[k].z;
    }
    for (const core::CollisionRecord& c : engine.take_collisions()) {
      collisional_xz += c.branch.z * c.impulse.x;  // (x_i - x_j)_z J_x: r (x) J, xz component
      const double m_eff = 0.5 * p.mass[c.i];
      const double jn = norm(c.impulse);
      dissipated += jn * jn * (1.0 - e) / (2.0 * m_eff * (1.0 + e));
    }
  }
  const double time = samples * window, volume = lz * box.length(0) * box.length(1);
  // Profile: least-squares slope of the bin means against the bin centres.
  double sz = 0, sv = 0, szz = 0, szv = 0, nb = 0;
  for (int b = 0; b < bins; ++b) {
    const double z = (b + 0.5) * lz / bins, v = vx[b] / count[b];
    sz += z, sv += v, szz += z * z, szv += z * v, nb += 1;
  }
  const double slope = (nb * szv - sz * sv) / (nb * szz - sz * sz);
  const double pi_xz = (kinetic_xz / samples + collisional_xz / time) / volume;
  const double heating = -pi_xz * rate * volume, loss = dissipated / time;
  INFO("slope " << slope << " (gamma_dot " << rate << "), heating " << heating << ", dissipation " << loss
                << ", kinetic share " << (kinetic_xz / samples / volume) / pi_xz);
  CHECK(slope == Approx(rate).epsilon(0.03));
  CHECK(heating == Approx(loss).epsilon(0.03));
}
