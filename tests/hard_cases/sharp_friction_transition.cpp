// SPEC §8, sharp friction transition: the step law (S* = 0) and the tanh law as S*/F* -> 0.
// The friction coefficient jumps from mu_1 to mu_2 across F*; a contact whose normal force
// crosses F* within a step must still obey the Coulomb limit of Eq. (1) exactly, and no
// energy may appear from the jump.
#include <catch2/catch.hpp>

#include "contact/model_choice.hpp"
#include "core/soft_sphere_engine.hpp"
#include "hard_cases/hard_case_support.hpp"
#include "rheometer/shear_run.hpp"
#include "support/dense_box.hpp"

using namespace granrheo;
using namespace granrheo::contact;

namespace {

// Worst |F_t| / (mu_p(|F_n|) |F_n|) over the contacts of the last recording evaluation; the
// recorded force is the total one, so F_n is its component along the branch vector.
template <class Engine, class Law>
double worst_coulomb_ratio(const Engine& engine, const Law& law, std::size_t& contacts) {
  double worst = 0.0;
  for (const auto& list : engine.recorded_contacts())
    for (const core::ContactForce& c : list) {
      const core::Vec3 n = (1.0 / norm(c.branch)) * c.branch;
      const double fn = dot(c.force, n);
      const double ft = norm(c.force - fn * n);
      const double limit = law.mu(std::abs(fn)) * std::abs(fn);
      if (limit > 0.0) worst = std::max(worst, ft / limit);
      ++contacts;
    }
  return worst;
}

template <class Law>
void check_bounded(const Law& law, std::uint64_t seed) {
  // Dense box with grains at ~0.5 m/s: collision forces ~1e-3 N, so F* = 1e-3 N puts many
  // contacts on the jump.
  auto b = testing::make_dense_box(800, 0.6, 0.5, 50.0, seed);
  const Material mat{};
  const double dt = mat.time_step(0.5e-3);
  core::SoftSphereEngine engine(b.particles, b.box, make_frictional_model(mat, law, dt),
                                {.time_step = dt, .skin = 1e-4});
  const double e0 = engine.particles().kinetic_energy() + engine.elastic_energy();
  double worst_energy = 0.0, worst_ratio = 0.0;
  std::size_t contacts = 0;
  for (int k = 0; k < 20; ++k) {
    engine.run(99);
    engine.record_contacts_at_next_evaluation();
    engine.step();
    worst_ratio = std::max(worst_ratio, worst_coulomb_ratio(engine, law, contacts));
    worst_energy = std::max(worst_energy, engine.particles().kinetic_energy() + engine.elastic_energy());
  }
  INFO("max E / E0 = " << worst_energy / e0 << ", max |Ft| / mu(Fn) Fn = " << worst_ratio << " over "
                       << contacts << " contact records");
  CHECK(testing::state_is_finite(engine.particles()));
  CHECK(contacts > 1000);
  CHECK(worst_energy <= e0 * 1.0001);  // dissipative contacts create no energy (0.01%: the
                                       // elastic energy of the tangential springs is not counted)
  CHECK(worst_ratio <= 1.0 + 1e-9);    // Coulomb limit kept on both sides of the jump
  CHECK(worst_ratio > 0.99);           // and reached: contacts do slide
}

}  // namespace

TEST_CASE("Sharp friction transition: the step law keeps the Coulomb limit and the energy bounded",
          "[hard_cases][sharp_friction]") {
  check_bounded(StepFriction(0.2, 0.7, 1e-3), 19);
}

TEST_CASE("Sharp friction transition: tanh at S*/F* = 1e-6 behaves as the step law",
          "[hard_cases][sharp_friction]") {
  check_bounded(TanhFriction(0.2, 0.7, 1e-3, 1e-9), 23);
}

TEST_CASE("Sharp friction transition: a shear cell with S*/F* = 1e-6 flows with mu_1 < mu < mu_2 friction",
          "[hard_cases][sharp_friction]") {
  // F* = P d^2 at I = 0.1: the contacts sit on both sides of the jump (seed paper Fig. 2).
  const auto s = testing::quick_scene(
      "[friction]\nlaw = \"tanh\"\nmu1 = 0.2\nmu2 = 0.7\ncritical_force_pd2 = 1.0\n"
      "transition_width_ratio = 1e-6\n[drive]\nmode = \"pressure\"\npressure = 1000.0\n"
      "inertial_number = 0.1\n[run]\nstrain = 4.0\ntransient_strain = 1.0\nprogress_seconds = 0.0\n");
  const rheometer::RunOutcome r = rheometer::run_shear_cell(s);
  const double mu = r.result("mu").mean, phi = r.result("volume_fraction").mean;
  INFO("mu = " << mu << ", phi = " << phi << ", max overlap " << testing::largest_overlap(r));
  CHECK(std::isfinite(mu));
  CHECK(std::isfinite(phi));
  // Between the Coulombian rheologies of mu_p = 0.2 (mu ~ 0.33) and 0.7 (mu ~ 0.45) at I = 0.1.
  CHECK(mu > 0.25);
  CHECK(mu < 0.55);
  CHECK(r.result("pressure").mean == Approx(1000.0).epsilon(0.05));
}
