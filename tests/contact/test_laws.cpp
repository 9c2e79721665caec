// Analytic tests of the contact laws: Hertz force and stiffness, restitution-to-damping map,
// friction laws, the Mindlin stick/slip limit, and parameter validation.
#include <catch2/catch.hpp>
#include <cmath>

#include "contact/model_choice.hpp"
#include "contact/restitution.hpp"
#include "core/errors.hpp"

using namespace granrheo;
using namespace granrheo::contact;
using core::Vec3;

TEST_CASE("Hertz normal force and stiffness match the analytic formulas", "[contact][hertz]") {
  const Material m{};
  const HertzNormal hertz{m.effective_modulus()};
  const double e_star = 1e7 / (2.0 * (1.0 - 0.09));
  REQUIRE(std::abs(hertz.effective_modulus / e_star - 1.0) < 1e-15);
  for (double r_eff : {2.5e-4, 5e-4, 1e-2}) {
    for (double delta : {1e-9, 1e-7, 1e-5, 1e-4}) {
      const double analytic = 4.0 / 3.0 * e_star * std::sqrt(r_eff) * std::pow(delta, 1.5);
      CHECK(std::abs(hertz.force(r_eff, delta) / analytic - 1.0) < 1e-12);
      const double a = HertzNormal::contact_radius(r_eff, delta);
      const double k_analytic = 2.0 * e_star * std::sqrt(r_eff * delta);  // dF/d delta
      CHECK(std::abs(hertz.tangent_stiffness(a) / k_analytic - 1.0) < 1e-12);
      // Stiffness is the derivative of the force; force is -dU/d delta (central differences,
      // truncation error ~ (h/delta)^2 ~ 1e-8).
      const double h = 1e-4 * delta;
      const double dF = (hertz.force(r_eff, delta + h) - hertz.force(r_eff, delta - h)) / (2 * h);
      CHECK(std::abs(dF / k_analytic - 1.0) < 1e-6);
      const double dU = (hertz.energy(r_eff, delta + h) - hertz.energy(r_eff, delta - h)) / (2 * h);
      CHECK(std::abs(dU / analytic - 1.0) < 1e-6);
    }
  }
}

TEST_CASE("Damping factor reproduces the true restitution of the dimensionless collision",
          "[contact][restitution]") {
  CHECK(damping_factor_from_restitution(1.0) == 0.0);
  CHECK(std::abs(restitution_from_damping_factor(0.0) - 1.0) < 1e-8);
  for (double e : {0.05, 0.2, 0.5, 0.9, 0.99}) {
    const double alpha = damping_factor_from_restitution(e);
    CHECK(std::abs(restitution_from_damping_factor(alpha) - e) < 1e-8);
  }
  // SPEC §1: the closed form alpha(0.2) = 1.0195 gives e = 0.2000 to within 1e-3.
  const double closed = damping_factor_closed_form(0.2);
  CHECK(closed == Approx(1.0195).epsilon(1e-4));
  CHECK(std::abs(restitution_from_damping_factor(closed) - 0.2) < 1e-3);
  CHECK_THROWS_AS(damping_factor_from_restitution(0.0), InputError);
  CHECK_THROWS_AS(damping_factor_from_restitution(1.5), InputError);
}

TEST_CASE("tanh friction law: values and limits", "[contact][friction]") {
  const TanhFriction law(0.2, 0.7, 30.0, 3.0);  // seed paper Fig. 1a
  CHECK(law.mu(30.0) == Approx(0.45).epsilon(1e-15));
  CHECK(law.mu(0.0) == Approx(0.2).epsilon(1e-7));      // tanh(-10) = -1 + 4e-9
  CHECK(law.mu(1e4) == Approx(0.7).epsilon(1e-15));
  CHECK(law.mu(33.0) == Approx(0.45 + 0.25 * std::tanh(1.0)).epsilon(1e-14));
  // Monotone between the limits.
  double last = law.mu(0.0);
  for (double f = 0.5; f < 100.0; f += 0.5) {
    CHECK(law.mu(f) >= last);
    last = law.mu(f);
  }
  // Step law is the limit S* -> 0 away from F*.
  const StepFriction step(0.2, 0.7, 30.0);
  for (double s : {1.0, 0.1, 0.01}) {
    const TanhFriction sharp(0.2, 0.7, 30.0, s);
    for (double f : {29.0, 31.0})
      CHECK(std::abs(sharp.mu(f) - step.mu(f)) <= 0.5 * (1.0 - std::tanh(1.0 / s)) + 1e-15);
  }
  CHECK(step.mu(29.999) == 0.2);
  CHECK(step.mu(30.0) == 0.7);
}

TEST_CASE("Mindlin spring sticks below mu Fn and slides at |Ft| = mu Fn", "[contact][mindlin]") {
  const Material m{};
  const double dt = 1e-6;
  const MindlinTangential<CoulombFriction> t{m.effective_shear_modulus(), 1.0, dt,
                                             CoulombFriction(0.5)};
  const Vec3 n{0, 0, 1};
  const double a = 1e-5, fn = 2e-3;
  const double kt = 8.0 * m.effective_shear_modulus() * a;
  TangentialSpring s;
  const Vec3 vt{1e-2, 0, 0};  // constant sliding velocity, no damping in the check below
  bool slipped = false;
  for (int k = 1; k < 2000; ++k) {
    const Vec3 ft = t.force(n, vt, a, 1.0 / a, 0.0, fn, s);
    const double stick = kt * k * dt * 1e-2;  // spring force if it had stuck throughout
    if (stick <= 0.5 * fn) {
      CHECK(std::abs(ft.x + stick) <= 1e-12 * stick);  // F_t = -k_t xi
      CHECK(!slipped);
    } else {
      slipped = true;
      CHECK(std::abs(norm(ft) - 0.5 * fn) <= 1e-12 * fn);  // |F_t| = mu Fn
      CHECK(std::abs(s.xi.x * kt - 0.5 * fn) <= 1e-9 * fn);  // spring reset consistently
    }
  }
  CHECK(slipped);
  // The spring is rotated into a new tangent plane keeping its length.
  TangentialSpring r{{1e-6, 0, 0}};
  const Vec3 tilted{std::sin(0.1), 0, std::cos(0.1)};
  t.force(tilted, {}, a, 1.0 / a, 0.0, 1e9, r);
  CHECK(std::abs(dot(r.xi, tilted)) < 1e-20);
  CHECK(norm(r.xi) == Approx(1e-6).epsilon(1e-12));
}

TEST_CASE("Invalid parameters are rejected with the key, value and allowed range",
          "[contact][input]") {
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  Material m{};
  m.restitution = 1.2;
  CHECK_THAT(message([&] { m.validate(); }), Catch::Contains("restitution = 1.2") &&
                                                Catch::Contains("(0, 1]"));
  m = {};
  m.poisson_ratio = 0.5;
  CHECK_THAT(message([&] { m.validate(); }), Catch::Contains("poisson_ratio = 0.5") &&
                                                Catch::Contains("(-1, 0.5)"));
  m = {};
  m.youngs_modulus = -1;
  CHECK_THAT(message([&] { m.validate(); }), Catch::Contains("youngs_modulus"));
  CHECK_THAT(message([] { CoulombFriction(-0.1); }), Catch::Contains("friction.mu = -0.1"));
  CHECK_THAT(message([] { TanhFriction(0.2, 0.7, 1.0, 0.0); }),
             Catch::Contains("friction.transition_width = 0") && Catch::Contains("> 0 N"));
  CHECK_THAT(message([] { make_contact_model(Material{}, FrictionSpec{}, 0.0); }),
             Catch::Contains("time_step = 0"));
  CHECK_THAT(message([] { make_contact_model(Material{}, FrictionSpec{.law = "glue"}, 1e-6); }),
             Catch::Contains("friction.law = \"glue\"") && Catch::Contains("none, coulomb, tanh, step, table, table2d"));
  core::Particles p;
  CHECK_THAT(message([&] { p.add({}, -1e-3, 2500); }), Catch::Contains("grain radius = -0.001"));
}

TEST_CASE("Model choice builds every law by name", "[contact][variant]") {
  for (std::string law : {"none", "coulomb", "tanh", "step"}) {
    FrictionSpec f;
    f.law = law;
    CHECK(friction_law_name(make_contact_model(Material{}, f, 1e-6)) == law);
  }
  STATIC_REQUIRE(!FrictionlessModel::needs_rotation);
  STATIC_REQUIRE(std::is_empty_v<FrictionlessModel::History>);
  STATIC_REQUIRE(FrictionalModel<TanhFriction>::needs_rotation);
}

TEST_CASE("The lane-parallel tanh of the tanh law equals std::tanh to round-off", "[contact][friction]") {
  // Every argument from -30 to 30 in steps of 1e-3, plus tiny, huge and signed zeros: within
  // 3e-16 absolute (about one ulp of 1), the same sign, and +-1 exactly beyond |x| = 20.
  using granrheo::simd::Pack;
  std::vector<double> xs = {0.0, -0.0, 1e-300, -1e-300, 1e-17, -1e-12, 1e-8, 19.999, 20.0, 25.0, -1e3, 1e300};
  for (int k = -30000; k <= 30000; ++k) xs.push_back(1e-3 * k + 1e-7);
  double worst = 0.0;
  for (std::size_t i = 0; i < xs.size(); i += Pack::size()) {
    Pack x([&](auto l) { return xs[std::min(i + l, xs.size() - 1)]; });
    const Pack t = granrheo::simd::tanh(x);
    for (std::size_t l = 0; l < Pack::size(); ++l) {
      const double exact = std::tanh(x[l]);
      worst = std::max(worst, std::abs(t[l] - exact));
      if (exact != 0.0) CHECK(std::signbit(t[l]) == std::signbit(exact));
      if (std::abs(x[l]) >= 20.0) CHECK(std::abs(t[l]) == 1.0);
    }
  }
  INFO("largest |error| " << worst);
  CHECK(worst <= 3e-16);
}
