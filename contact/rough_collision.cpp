#include "contact/rough_collision.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "contact/friction_registry.hpp"
#include "contact/restitution.hpp"

namespace granrheo::contact {

RoughCollision::RoughCollision(RoughCollisionParams params, RigidFrictionLaw law)
    : params_(params), law_(std::move(law)) {
  require(params_.restitution > 0.0 && params_.restitution <= 1.0, "material.restitution",
          params_.restitution, "(0, 1]");
  require(params_.tangential_restitution >= -1.0 && params_.tangential_restitution <= 1.0,
          "engine.tangential_restitution", params_.tangential_restitution,
          "[-1, 1] (-1 smooth, 0 sticking without rebound, 1 perfectly rough)");
  require(params_.tc_smooth_fraction >= 0.0 && params_.tc_smooth_fraction <= 1.0, "engine.tc_smooth_below",
          params_.tc_smooth_fraction, "[0, 1] (a fraction of t_c)");
  require(params_.coulomb_budget >= 1.0, "coulomb_budget", params_.coulomb_budget, ">= 1");
  require(params_.effective_modulus >= 0.0, "material.youngs_modulus", params_.effective_modulus, ">= 0");
  const bool force_dependent = std::holds_alternative<TanhFriction>(law_) || std::holds_alternative<StepFriction>(law_) ||
                               std::holds_alternative<TableFriction>(law_);
  if (force_dependent)
    require(params_.effective_modulus > 0.0, "material.youngs_modulus", params_.effective_modulus,
            "> 0 for a force-dependent friction law in the rigid limit (mu_p is taken at the "
            "mean force J_n / t_c of the Hertz collision)");
}

double RoughCollision::friction_coefficient(double fn) const {
  return std::visit(
      [fn](const auto& law) -> double {
        if constexpr (std::is_same_v<std::decay_t<decltype(law)>, SmoothSurface>) return 0.0;
        else return law.mu(fn);
      },
      law_);
}

core::ImpactOutcome RoughCollision::resolve(const core::ImpactInput& in) const {
  using core::Vec3;
  core::ImpactOutcome out;
  const Vec3& n = in.normal;
  const Vec3& g = in.contact_velocity;
  const double inv_m = in.inv_mass_i + in.inv_mass_j;  // 1/m*
  const double gn = dot(g, n);                          // < 0: approaching
  const double speed = -gn;
  if (params_.effective_modulus > 0.0 && speed > 0.0) {
    const double reff = in.radius_i * in.radius_j / (in.radius_i + in.radius_j);
    out.contact_time = hertz_collision_time(1.0 / inv_m, reff, params_.effective_modulus, speed);
  }
  out.elastic = params_.tc_model && out.contact_time > 0.0 &&
                (in.since_last_i < out.contact_time || in.since_last_j < out.contact_time);
  const double e = out.elastic ? 1.0 : params_.restitution;
  const double jn = (1.0 + e) * speed / inv_m;  // [N s]
  out.normal_impulse = jn;
  out.impulse = jn * n;
  // Deep inside t_c (a grain rattling in a wedge or a touching cluster) frictional collisions
  // could still collapse: those stay smooth, and smooth elastic sequences end.
  const bool smooth = out.elastic && (!params_.tc_keeps_friction ||
                                      std::min(in.since_last_i, in.since_last_j) <
                                          params_.tc_smooth_fraction * out.contact_time);
  if (smooth || !rotates()) return out;

  const Vec3 gt = g - gn * n;
  const double gt_norm = norm(gt);
  if (!(gt_norm > 0.0)) return out;
  // 1/m_t: the tangential contact velocity changes by J_t / m_t (spheres, impulse at the contact).
  const double inv_mt = inv_m + in.radius_i * in.radius_i * in.inv_inertia_i +
                        in.radius_j * in.radius_j * in.inv_inertia_j;
  const double stick = (1.0 + params_.tangential_restitution) * gt_norm / inv_mt;
  const double force = out.contact_time > 0.0 ? jn / out.contact_time
                                              : std::numeric_limits<double>::infinity();
  out.friction_coefficient = friction_coefficient(force);
  const double slide = out.friction_coefficient * (out.elastic ? 1.0 : params_.coulomb_budget) * jn;
  out.sliding = slide < stick;
  out.impulse -= ((out.sliding ? slide : stick) / gt_norm) * gt;
  return out;
}

RoughCollision make_rough_collision(const Material& m, const FrictionSpec& f, const WaltonOptions& o) {
  RoughCollisionParams p;
  p.restitution = m.restitution;
  p.tangential_restitution = o.tangential_restitution;
  p.effective_modulus = m.effective_modulus();
  p.tc_model = o.tc_model;
  p.tc_keeps_friction = o.tc_keeps_friction;
  p.tc_smooth_fraction = o.tc_smooth_fraction;
  p.coulomb_budget = o.soft_coulomb_budget ? coulomb_budget_factor(m.restitution) : 1.0;
  require_law_for(f, &FrictionEngines::rigid, "in the rigid limit", "its collision rule takes mu_p of the impulse alone");
  const RigidFrictionLaw law = std::visit(
      [](const auto& l) -> RigidFrictionLaw {
        using L = std::decay_t<decltype(l)>;
        if constexpr (std::is_same_v<L, NoFriction>) return SmoothSurface{};
        else if constexpr (std::is_constructible_v<RigidFrictionLaw, L>) return l;
        else throw InputError(std::string("friction.law = \"") + std::string(L::name) + "\" is not offered in the rigid limit");
      },
      make_friction(f).force);
  return RoughCollision(p, law);
}

}  // namespace granrheo::contact
