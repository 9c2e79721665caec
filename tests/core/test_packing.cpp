// Random dense packings: no overlap above the tolerance (checked against every pair), the same
// packing whatever the thread count, fixed grains untouched, hard faces respected.
#include <omp.h>

#include <catch2/catch.hpp>
#include <cmath>

#include "core/overlap_relaxation.hpp"
#include "core/packing.hpp"

using namespace granrheo::core;

namespace {

// Largest overlap over all pairs, by brute force [m].
double largest_overlap(const Particles& p, const Box& box) {
  double worst = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j)
      if (!p.frozen[i] || !p.frozen[j])
        worst = std::max(worst, p.radius[i] + p.radius[j] -
                                    norm(box.minimum_image_any(p.position[i] - p.position[j])));
  return worst;
}

double box_edge(std::size_t n, double d, double phi) {
  return std::cbrt(static_cast<double>(n) * std::numbers::pi * d * d * d / 6.0 / phi);
}

}  // namespace

TEST_CASE("A periodic packing at phi = 0.6 has no overlap above its tolerance", "[core][packing]") {
  const double d = 1e-3, phi = 0.6;
  const std::size_t n = 3000;
  const double l = box_edge(n, d, phi);
  const Box box({0, 0, 0}, {l, l, l}, {true, true, true});
  Particles p;
  add_random_packing(p, box, {.count = n, .diameter = d, .overlap_tolerance = 1e-3, .seed = 3});
  REQUIRE(p.size() == n);
  CHECK(largest_overlap(p, box) <= 1e-3 * d * (1 + 1e-9));
  CHECK(volume_fraction(p, box) == Approx(phi).epsilon(1e-12));
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      CHECK(p.position[i][k] >= box.lo()[k]);
      CHECK(p.position[i][k] < box.hi()[k]);
    }
}

TEST_CASE("A polydisperse packing between hard faces stays inside them", "[core][packing]") {
  const double d = 1e-3;
  const std::size_t n = 2000;
  // phi = 0.53 of the box (the mean grain volume is 1.04 that of d), ~0.57 of the volume the
  // centres can reach between the faces.
  const double l = box_edge(n, d, 0.51);
  const Box box({0, 0, 0}, {l, l, l}, {true, true, false});
  Particles p;
  add_random_packing(p, box, {.count = n, .diameter = d, .polydispersity = 0.2,
                              .overlap_tolerance = 1e-4, .seed = 5});
  CHECK(largest_overlap(p, box) <= 1e-4 * d * (1 + 1e-9));
  for (std::size_t i = 0; i < n; ++i) {
    CHECK(p.position[i].z >= p.radius[i] * (1 - 1e-12));
    CHECK(p.position[i].z <= l - p.radius[i] * (1 - 1e-12));
  }
}

TEST_CASE("The packing does not depend on the thread count", "[core][packing]") {
  const double d = 1e-3;
  const std::size_t n = 4000;
  const double l = box_edge(n, d, 0.58);
  const Box box({0, 0, 0}, {l, l, l}, {true, true, true});
  auto build = [&](int threads) {
    const int before = omp_get_max_threads();
    omp_set_num_threads(threads);
    Particles p;
    add_random_packing(p, box, {.count = n, .diameter = d, .seed = 11});
    omp_set_num_threads(before);
    return p;
  };
  const Particles one = build(1), two = build(2);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) REQUIRE(one.position[i][k] == two.position[i][k]);
}

TEST_CASE("Overlap relaxation leaves fixed grains where they are and pushes the others off them",
          "[core][packing]") {
  const double d = 1.0, l = 6.0;
  const Box box({0, 0, 0}, {l, l, l}, {true, true, true});
  Particles p;
  p.add({3.0, 3.0, 3.0}, 0.5, 1.0);  // fixed
  p.add({3.5, 3.0, 3.0}, 0.5, 1.0);  // overlaps it by half a diameter
  p.add({3.0, 3.6, 3.1}, 0.5, 1.0);
  OverlapRelaxation relaxation(p, box, 1, 0.2 * d);
  const RelaxationResult r = relaxation.relax(1.0, 1e-9, 1000);
  relaxation.store(p);
  CHECK(r.worst_overlap <= 1e-9);
  CHECK(p.position[0].x == 3.0);
  CHECK(p.position[0].y == 3.0);
  CHECK(p.position[0].z == 3.0);
  CHECK(largest_overlap(p, box) <= 1e-9);
}

TEST_CASE("A packing beyond random close packing is refused with its volume fraction", "[core][packing]") {
  const double d = 1e-3;
  const std::size_t n = 500;
  const double l = box_edge(n, d, 0.65);
  const Box box({0, 0, 0}, {l, l, l}, {true, true, true});
  Particles p;
  CHECK_THROWS_WITH(add_random_packing(p, box, {.count = n, .diameter = d}),
                    Catch::Contains("packing volume fraction") && Catch::Contains("0.63"));
}
