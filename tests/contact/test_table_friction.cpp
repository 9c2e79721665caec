// Tabulated friction law: monotone-cubic (Fritsch-Carlson) interpolation through the nodes,
// no overshoot, constant beyond the ends, and rejection of malformed tables.
#include <catch2/catch.hpp>

#include "support/error_message.hpp"
#include <cmath>
#include <string>

#include "contact/friction_laws.hpp"
#include "core/errors.hpp"

using namespace granrheo;
using namespace granrheo::contact;

using granrheo::testing::message_of;

TEST_CASE("Table friction passes through its nodes and is constant beyond the ends",
          "[contact][friction][table]") {
  STATIC_REQUIRE(FrictionLaw<TableFriction>);
  const TableFriction law({0.0, 1.0, 2.0, 5.0}, {0.2, 0.25, 0.6, 0.7});
  CHECK(law.mu(0.0) == 0.2);
  CHECK(law.mu(1.0) == Approx(0.25).epsilon(1e-15));
  CHECK(law.mu(2.0) == Approx(0.6).epsilon(1e-15));
  CHECK(law.mu(5.0) == 0.7);
  CHECK(law.mu(1e9) == 0.7);
  const TableFriction shifted({1.0, 3.0}, {0.3, 0.5});
  CHECK(shifted.mu(0.0) == 0.3);  // below the first force
  CHECK(shifted.mu(2.0) == Approx(0.4).epsilon(1e-15));  // two points: linear
}

TEST_CASE("Table friction is monotone and continuous with no overshoot", "[contact][friction][table]") {
  // A step-like table: a plain cubic spline would overshoot above 0.7 and below 0.2.
  const TableFriction law({0.0, 0.9, 1.0, 1.1, 3.0}, {0.2, 0.2, 0.45, 0.7, 0.7});
  double last = law.mu(0.0);
  for (double f = 0.0; f <= 3.5; f += 1e-4) {
    const double m = law.mu(f);
    CHECK(m >= last - 1e-15);
    CHECK(m >= 0.2 - 1e-15);
    CHECK(m <= 0.7 + 1e-15);
    last = m;
  }
  // Flat where the table is flat (zero slopes at both ends of a flat interval).
  CHECK(law.mu(0.5) == Approx(0.2).epsilon(1e-15));
  CHECK(law.mu(2.0) == Approx(0.7).epsilon(1e-15));
  // Continuity at the nodes.
  for (double node : {0.9, 1.0, 1.1})
    CHECK(std::abs(law.mu(node * (1 + 1e-12)) - law.mu(node * (1 - 1e-12))) < 1e-9);
  // A decreasing table stays monotone (decreasing) too.
  const TableFriction falling({0.0, 1.0, 2.0}, {0.8, 0.3, 0.1});
  for (double f = 0.0; f < 2.0; f += 1e-3) CHECK(falling.mu(f + 1e-3) <= falling.mu(f) + 1e-15);
}

TEST_CASE("Table friction converges to a smooth law it samples", "[contact][friction][table]") {
  // Monotone cubic Hermite with three-point slopes: interpolation error O(h^3) where smooth.
  const TanhFriction tanh_law(0.2, 0.7, 1.0, 0.1);
  double previous_error = 1.0;
  for (int nodes : {41, 81, 161}) {
    std::vector<double> f, m;
    for (int k = 0; k < nodes; ++k) {
      f.push_back(2.0 * k / (nodes - 1));
      m.push_back(tanh_law.mu(f.back()));
    }
    const TableFriction table(f, m);
    double error = 0.0;
    for (double x = 0.0; x <= 2.0; x += 1e-3) error = std::max(error, std::abs(table.mu(x) - tanh_law.mu(x)));
    CHECK(error < previous_error / 3.5);  // at least ~h^2 convergence, h^3 expected
    previous_error = error;
  }
  CHECK(previous_error < 2e-5);
}

TEST_CASE("Table friction takes a SIMD-like pack lane by lane", "[contact][friction][table]") {
  struct Pack2 {
    double v[2];
    static constexpr std::size_t size() { return 2; }
    double& operator[](std::size_t i) { return v[i]; }
    double operator[](std::size_t i) const { return v[i]; }
  };
  const TableFriction law({0.0, 2.0}, {0.2, 0.6});
  const Pack2 out = law.mu(Pack2{{1.0, 3.0}});
  CHECK(out[0] == Approx(0.4));
  CHECK(out[1] == 0.6);
}

TEST_CASE("Malformed tables are rejected with the key, value and rule", "[contact][friction][table][input]") {
  CHECK_THAT(message_of([] { TableFriction({1.0}, {0.3}); }),
             Catch::Contains("friction.table.points = 1") && Catch::Contains(">= 2"));
  CHECK_THAT(message_of([] { TableFriction({0.0, 1.0}, {0.3}); }),
             Catch::Contains("friction.table.mu values = 1"));
  CHECK_THAT(message_of([] { TableFriction({0.0, 2.0, 1.0}, {0.2, 0.3, 0.4}); }),
             Catch::Contains("friction.table.force[2] = 1") && Catch::Contains("strictly increasing"));
  CHECK_THAT(message_of([] { TableFriction({0.0, 1.0, 1.0}, {0.2, 0.3, 0.4}); }),
             Catch::Contains("strictly increasing"));
  CHECK_THAT(message_of([] { TableFriction({-1.0, 1.0}, {0.2, 0.3}); }),
             Catch::Contains("friction.table.force[0] = -1") && Catch::Contains(">= 0 N"));
  CHECK_THAT(message_of([] { TableFriction({0.0, 1.0}, {0.2, -0.3}); }),
             Catch::Contains("friction.table.mu[1] = -0.3") && Catch::Contains(">= 0"));
  CHECK_THAT(message_of([] { TableFriction({0.0, NAN}, {0.2, 0.3}); }),
             Catch::Contains("friction.table.force[1]"));
}
