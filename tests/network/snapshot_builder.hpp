#pragma once
// Hand-built snapshots for the network tests: grains placed one by one (ids offset from the
// array index, to test the id lookup) and contacts given by their forces.
#include <array>
#include <cmath>
#include <cstdint>

#include "rheometer/run_file.hpp"

namespace granrheo::testing {

struct SnapshotBuilder {
  static constexpr double diameter = 1e-3;  ///< [m]
  rheometer::Snapshot snapshot;

  SnapshotBuilder() { snapshot.has_contacts = true; }

  /// Adds a grain at (x, y, z) [m] of the given body; returns its id.
  std::uint32_t grain(double x, double y, double z, std::uint8_t body = 0) {
    const auto id = static_cast<std::uint32_t>(1000 + snapshot.id.size());
    snapshot.position.push_back({x, y, z});
    snapshot.velocity.push_back({0.0, 0.0, 0.0});
    snapshot.radius.push_back(0.5 * diameter);
    snapshot.id.push_back(id);
    snapshot.body.push_back(body);
    return id;
  }

  const std::array<double, 3>& position_of(std::uint32_t id) const { return snapshot.position[id - 1000]; }

  /// Contact between grains i and j with normal force fn [N]; the branch x_i - x_j from the
  /// positions unless given (periodic images).
  rheometer::ContactRow& contact(std::uint32_t i, std::uint32_t j, double fn, double mu = 0.5,
                                 bool sliding = false) {
    const auto& a = position_of(i);
    const auto& b = position_of(j);
    return contact(i, j, fn, {a[0] - b[0], a[1] - b[1], a[2] - b[2]}, mu, sliding);
  }
  rheometer::ContactRow& contact(std::uint32_t i, std::uint32_t j, double fn,
                                 std::array<double, 3> branch, double mu = 0.5, bool sliding = false) {
    rheometer::ContactRow c;
    c.i = i;
    c.j = j;
    c.normal_force = fn;
    c.tangential_force = sliding ? mu * fn : 0.0;
    c.sliding = sliding ? 1 : 0;
    c.friction_coefficient = mu;
    c.branch = branch;
    const double length = std::sqrt(branch[0] * branch[0] + branch[1] * branch[1] + branch[2] * branch[2]);
    for (int a = 0; a < 3; ++a) c.force[a] = fn * branch[a] / length;
    snapshot.contacts.push_back(c);
    return snapshot.contacts.back();
  }
};

/// An n x n x n simple cubic lattice of free grains of spacing d, periodic in x, y and z (the
/// branches are minimum images), every contact with normal force fn [N]: Z = 6 everywhere.
inline SnapshotBuilder periodic_cubic_lattice(int n, double fn) {
  SnapshotBuilder b;
  const double d = SnapshotBuilder::diameter;
  auto id = [n](int x, int y, int z) { return static_cast<std::uint32_t>(1000 + (x * n + y) * n + z); };
  for (int x = 0; x < n; ++x)
    for (int y = 0; y < n; ++y)
      for (int z = 0; z < n; ++z) b.grain(x * d, y * d, z * d);
  for (int x = 0; x < n; ++x)
    for (int y = 0; y < n; ++y)
      for (int z = 0; z < n; ++z) {
        b.contact(id(x, y, z), id((x + 1) % n, y, z), fn, {-d, 0.0, 0.0});
        b.contact(id(x, y, z), id(x, (y + 1) % n, z), fn, {0.0, -d, 0.0});
        b.contact(id(x, y, z), id(x, y, (z + 1) % n), fn, {0.0, 0.0, -d});
      }
  return b;
}

}  // namespace granrheo::testing
