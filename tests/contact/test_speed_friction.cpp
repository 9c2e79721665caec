// Friction depending on the sliding speed (contact/speed_friction.hpp): the tabulated speed
// law against its formula within the interpolation bound, its limits, the pack path equal to
// the scalar one, the two combinations, and bad parameters refused.
#include <catch2/catch.hpp>

#include <cmath>

#include "contact/model_choice.hpp"
#include "contact/speed_friction.hpp"
#include "core/errors.hpp"
#include "support/error_message.hpp"

using namespace granrheo::contact;
using granrheo::InputError;

TEST_CASE("the log speed law is tabulated within its interpolation bound", "[contact][speed]") {
  const double a = 0.3, v0 = 1e-2, v_max = 10.0;
  const LogSpeedLaw law(a, v0, true);
  const SpeedTable table([&](double v) { return law(v); }, v_max);
  // Linear in w = sqrt(v/v_max) with N - 1 = 4096 steps: error <= h^2/8 max|g''(w)|. With
  // g = a ln(1 + v_max w^2/v0), |g''(w)| <= 2 a v_max/v0 (at w = 0), so the bound is
  // a v_max / (4 (N-1)^2 v0) = 4.5e-6 here.
  const double steps = static_cast<double>(table.nodes() - 1);
  const double bound = a * v_max / (4.0 * steps * steps * v0);
  double worst = 0.0;
  for (double v = 0.0; v <= v_max; v += v_max / 99991.0) worst = std::max(worst, std::abs(table(v) - law(v)));
  INFO("worst " << worst << ", bound " << bound);
  CHECK(worst <= bound);
  CHECK(worst > 0.0);  // it is a table, not the formula
  // Limits: exact at v = 0 (factor 1), constant beyond v_max, negative speeds read as 0.
  CHECK(table(0.0) == 1.0);
  CHECK(table(v_max) == Approx(law(v_max)).epsilon(1e-12));
  CHECK(table(100.0 * v_max) == table(v_max));
  CHECK(table(-1.0) == 1.0);
}

TEST_CASE("the pack path of a speed law equals the scalar one", "[contact][speed]") {
  const LogSpeedLaw law(-0.2, 5e-3, false);
  const SpeedTable table([&](double v) { return law(v); }, 2.0);
  using granrheo::simd::Pack;
  Pack v([](auto l) { return 0.37 * static_cast<double>(l) * static_cast<double>(l) + 1e-4; });
  const Pack g = table(v);
  for (int l = 0; l < granrheo::simd::width; ++l) CHECK(g[l] == table(static_cast<double>(v[l])));
}

TEST_CASE("force and speed laws combine as product or sum, never below zero", "[contact][speed]") {
  const TanhFriction force(0.2, 0.7, 1.0, 0.1);
  const LogSpeedLaw strengthening(0.5, 1e-2, true);
  const SpeedDependentFriction product(force, SpeedTable([&](double v) { return strengthening(v); }, 10.0),
                                       SpeedCombination::product);
  // At rest the force law itself; at speed the factor 1 + a ln(1 + v/v0) on it.
  CHECK(product.mu(0.0) == Approx(force.mu(0.0)).epsilon(1e-14));
  CHECK(product.mu(5.0, 0.0) == Approx(force.mu(5.0)).epsilon(1e-14));
  CHECK(product.mu(5.0, 0.1) == Approx(force.mu(5.0) * (1.0 + 0.5 * std::log1p(10.0))).epsilon(1e-6));
  CHECK(product.mu(0.0, 0.1) > product.mu(0.0, 0.01));
  // Weakening as a sum: mu_2 - 0.3 ln(1 + v/v0) is floored at 0.
  const LogSpeedLaw weakening(-0.3, 1e-3, false);
  const SpeedDependentFriction sum(force, SpeedTable([&](double v) { return weakening(v); }, 10.0), SpeedCombination::sum);
  CHECK(sum.mu(5.0, 1e-3) == Approx(force.mu(5.0) - 0.3 * std::log(2.0)).epsilon(1e-6));
  CHECK(sum.mu(5.0, 5.0) == 0.0);
  // A factor that turns negative is refused when the law is made.
  const LogSpeedLaw too_weak(-0.5, 1e-3, true);
  CHECK_THROWS_AS(SpeedDependentFriction(force, SpeedTable([&](double v) { return too_weak(v); }, 10.0),
                                         SpeedCombination::product),
                  InputError);
}

TEST_CASE("a speed table law reproduces its table and refuses bad ones", "[contact][speed]") {
  FrictionSpec f;
  f.law = "coulomb";
  f.speed.law = "table";
  f.speed.table_v = {0.0, 0.01, 0.1, 1.0};
  f.speed.table_value = {1.0, 1.2, 1.5, 1.6};
  const SpeedTable t = make_speed_table(f.speed);
  for (std::size_t k = 0; k < f.speed.table_v.size(); ++k)
    CHECK(t(f.speed.table_v[k]) == Approx(f.speed.table_value[k]).epsilon(2e-4));
  CHECK(t(5.0) == Approx(1.6));  // constant beyond the last speed
  // Monotone table, monotone law (no overshoot of the cubic, no wiggle of the grid).
  double last = 0.0;
  for (double v = 0.0; v < 2.0; v += 1e-4) {
    CHECK(t(v) >= last - 1e-12);
    last = t(v);
  }
  f.speed.table_value = {1.0, 1.2, 1.5};
  CHECK_THAT(granrheo::testing::message_of([&] { make_speed_table(f.speed); }),
             Catch::Contains("friction.speed_table_value values = 3"));
  f.speed.table_value = {1.0, 1.2, 1.5, 1.6};
  f.speed.table_v = {0.0, 0.1, 0.01, 1.0};
  CHECK_THAT(granrheo::testing::message_of([&] { make_speed_table(f.speed); }),
             Catch::Contains("friction.speed_table_v[2] = 0.01") && Catch::Contains("strictly increasing"));
  f.speed.law = "cubic";
  CHECK_THROWS_AS(make_speed_table(f.speed), InputError);
}

TEST_CASE("a 2-D table mu_p(Fn, v_t) is its bilinear table within the resampling bound", "[contact][speed]") {
  const std::vector<double> forces = {0.0, 0.5, 2.0}, speeds = {0.0, 0.01, 0.1};
  const std::vector<std::vector<double>> mu = {{0.2, 0.25, 0.3}, {0.3, 0.36, 0.4}, {0.6, 0.65, 0.72}};
  const Table2DFriction law(forces, speeds, mu);
  // The resampled grid is bilinear in w = sqrt(x / x_last) with h = 1/256: a grid cell spans at
  // most 2h of each axis' range, so the error is at most the table's steepest slopes times that.
  double slope_f = 0.0, slope_v = 0.0;
  for (std::size_t i = 0; i + 1 < forces.size(); ++i)
    for (std::size_t j = 0; j < speeds.size(); ++j)
      slope_f = std::max(slope_f, std::abs(mu[i + 1][j] - mu[i][j]) / (forces[i + 1] - forces[i]));
  for (std::size_t i = 0; i < forces.size(); ++i)
    for (std::size_t j = 0; j + 1 < speeds.size(); ++j)
      slope_v = std::max(slope_v, std::abs(mu[i][j + 1] - mu[i][j]) / (speeds[j + 1] - speeds[j]));
  const double h = 1.0 / (Table2DFriction::nodes - 1);
  const double bound = 2.0 * h * (slope_f * forces.back() + slope_v * speeds.back());
  double worst = 0.0;
  for (double f = 0.0; f <= 2.5; f += 2.5 / 613)
    for (double v = 0.0; v <= 0.12; v += 0.12 / 587) worst = std::max(worst, std::abs(law.mu(f, v) - law.exact(f, v)));
  INFO("worst " << worst << ", bound " << bound);
  CHECK(worst <= bound);
  // The table's own nodes and its limits: constant beyond the last force and speed.
  CHECK(law.mu(0.0, 0.0) == Approx(0.2).epsilon(1e-12));
  CHECK(law.mu(2.0, 0.1) == Approx(0.72).epsilon(1e-12));
  CHECK(law.mu(50.0, 7.0) == Approx(0.72).epsilon(1e-12));
  CHECK(law.exact(0.5, 0.01) == Approx(0.36));
  CHECK(law.mu(0.5, 0.01) == Approx(0.36).margin(bound));
  // Packs as scalars.
  using granrheo::simd::Pack;
  const Pack fn([](auto l) { return 0.3 * static_cast<double>(l); }), vt([](auto l) { return 0.013 * static_cast<double>(l); });
  const Pack m = law.mu(fn, vt);
  for (int l = 0; l < granrheo::simd::width; ++l)  // the same sums, contracted differently
    CHECK(m[l] == Approx(law.mu(static_cast<double>(fn[l]), static_cast<double>(vt[l]))).epsilon(1e-14));
  // Bad tables name the entry.
  CHECK_THAT(granrheo::testing::message_of([&] { Table2DFriction({0.0, 1.0}, {0.0, 0.1}, {{0.2, 0.3}, {0.4}}); }),
             Catch::Contains("friction.table_mu[1] entries = 1"));
  CHECK_THAT(granrheo::testing::message_of([&] { Table2DFriction({0.0, 1.0}, {0.1, 0.1}, {{0.2, 0.3}, {0.4, 0.5}}); }),
             Catch::Contains("friction.table_speeds[1] = 0.1") && Catch::Contains("strictly increasing"));
  CHECK_THAT(granrheo::testing::message_of([&] { Table2DFriction({0.0, 1.0}, {0.0, 0.1}, {{0.2, -0.3}, {0.4, 0.5}}); }),
             Catch::Contains("friction.table_mu[0][1] = -0.3"));
}
