#include "rheometer/engine_choice.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "contact/friction_registry.hpp"
#include "rheometer/engine_capabilities.hpp"
#include "rheometer/scene_physics.hpp"

namespace granrheo::rheometer {

double rigidity_number(const Scene& s) {
  const double gap = s.cell.height_d * s.grains.diameter;
  const double rate = imposed_shear_rate(s, gap);
  return s.grains.density * s.grains.diameter * s.grains.diameter * rate * rate / s.material.youngs_modulus;
}

RigidCostModel rigid_cost_model(const Scene& s) {
  // Measured on the quick cell (1441 and 1566 grains, mu_p = 0.5, e = 0.2, one core,
  // docs/rigid.md): soft CPU per grain and strain A k^(-1/2), A = 1.1e-7 s at global phi 0.50
  // and 1.55e-7 s at 0.55 (dt ∝ E^(-1/2)); rigid 7.0e-5 s at 0.50 and 5.5e-4 s at 0.55
  // (250 and 2500 collisions per grain and strain, E-independent to within a factor 2): the
  // neighbour-list engine's 8.7e-5 and 7.4e-4 (0.55 and 0.40 of the cell-crossing engine's
  // 1.6e-4 and 1.85e-3) times 0.80 and 0.74, its branch-free list walks on the same
  // trajectories (the auto shell's further ~10% left out: it changes the realization).
  // Both interpolated log-linearly in phi and extrapolated within [0.40, 0.60]; the
  // statistical error per unit strain was the same for both engines to within 20%.
  const double phi = std::clamp(s.drive.volume_fraction, 0.40, 0.60);
  const double w = (phi - 0.50) / 0.05;
  RigidCostModel m;
  m.rigidity = rigidity_number(s);
  m.soft_per_grain_strain = 1.1e-7 * std::pow(1.55e-7 / 1.1e-7, w) / std::sqrt(m.rigidity);
  m.rigid_per_grain_strain = 7.0e-5 * std::pow(5.5e-4 / 7.0e-5, w);
  m.crossover = std::pow(1.1e-7 * std::pow(1.55e-7 / 1.1e-7, w) / m.rigid_per_grain_strain, 2.0);
  return m;
}

double contact_dynamics_per_grain_strain(const Scene& s) {
  // Measured on the quick cell (1566 grains, volume-imposed at global phi 0.555, mu_p = 0.5,
  // tolerance 1e-4, one core): 5.0e-6 s per grain and step at gamma_dot h = 1e-3. The cost of
  // a step is its sweeps (docs/contact_dynamics.md, "What accuracy costs"; quick cell, I = 0.1):
  // 146, 164, 198 a step at gamma_dot h = 1e-3, 3e-3, 1e-2 (as (gamma_dot h)^0.13); 164 and
  // 50 at tolerance 1e-4 and 1e-3 (as tolerance^-0.52); Coulomb 146, tanh (S*/F* = 0.1) 200,
  // step 194 at F*/(P d^2) = 1 (the bisection onto the filled jump and its rounds included).
  constexpr double per_grain_step = 5.0e-6, beta = 0.13, tolerance_exponent = -0.52;
  const double strain_per_step = s.time.cd_strain_per_step;
  const std::string_view law = contact::friction_law(s.friction.law).cost_like;
  const double law_factor = law == "step" ? 194.0 / 146.0 : law == "tanh" ? 200.0 / 146.0 : 1.0;
  return per_grain_step * law_factor * std::pow(strain_per_step / 1e-3, beta) *
         std::pow(s.engine.cd.tolerance / 1e-4, tolerance_exponent) / strain_per_step;
}

namespace {

// The soft engine against the event-driven one, as before contact dynamics existed: the
// rigid engine where its row accepts the scene and the measured crossover (or
// engine.auto_rigid_below) says it is cheaper.
EngineChoice soft_or_event_driven(const Scene& s) {
  if (const auto refusal = engine_refusal(s, EngineKind::rigid)) {
    std::string why = refusal->message;
    const std::string prefix = "engine.kind = \"rigid\" ";
    if (why.rfind(prefix, 0) == 0) why = "the rigid engine " + why.substr(prefix.size());
    why = why.substr(0, why.find(';'));
    return {EngineKind::soft, "engine auto: soft, because " + why};
  }
  std::ostringstream why;
  const RigidCostModel m = rigid_cost_model(s);
  const bool given = s.engine.auto_rigid_below > 0.0;
  const double below = given ? s.engine.auto_rigid_below : m.crossover;
  const bool rigid = m.rigidity < below;
  why << "engine auto: " << (rigid ? "rigid" : "soft") << ", because rho d^2 gamma_dot^2 / E = " << m.rigidity
      << (rigid ? " < " : " >= ") << below
      << (given ? " (engine.auto_rigid_below)" : " (the measured crossover at this phi, docs/rigid.md)")
      << "; expected CPU per grain and unit strain: soft ~" << m.soft_per_grain_strain << " s, rigid ~"
      << m.rigid_per_grain_strain << " s";
  // The price of the cheaper engine, measured with identical packings (docs/rigid.md).
  if (rigid)
    why << "; mind that the rigid P/(rho d^2 gamma_dot^2) was measured 9% (global phi 0.50) and 33% (0.55) "
           "below the soft engine's at the same E, mu within 3% (the TC model's elastic recollisions)";
  return {rigid ? EngineKind::rigid : EngineKind::soft, why.str()};
}

}  // namespace

EngineChoice choose_engine(const Scene& s) {
  if (s.engine.kind != EngineKind::automatic)
    return {s.engine.kind, std::string("engine.kind = \"") + capabilities(s.engine.kind).name + "\""};
  EngineChoice first = soft_or_event_driven(s);
  // Contact dynamics where its row accepts the scene and it is cheaper than that choice
  // (a given engine.auto_rigid_below keeps the soft engine above it).
  if (engine_refusal(s, EngineKind::contact_dynamics)) return first;
  const RigidCostModel m = rigid_cost_model(s);
  const double cd = contact_dynamics_per_grain_strain(s);
  const double other = first.kind == EngineKind::rigid ? m.rigid_per_grain_strain : m.soft_per_grain_strain;
  if (cd >= other || (first.kind == EngineKind::soft && s.engine.auto_rigid_below > 0.0 && m.rigidity >= s.engine.auto_rigid_below))
    return first;
  std::ostringstream why;
  why << "engine auto: contact_dynamics, because its expected CPU per grain and unit strain ~" << cd
      << " s (time.cd_strain_per_step = " << s.time.cd_strain_per_step << ") is below the "
      << (first.kind == EngineKind::rigid ? "rigid" : "soft") << " engine's ~" << other
      << " s at rho d^2 gamma_dot^2 / E = " << m.rigidity << " (" << first.reason.substr(first.reason.find("because") + 8)
      << ")";
  return {EngineKind::contact_dynamics, why.str()};
}

}  // namespace granrheo::rheometer
