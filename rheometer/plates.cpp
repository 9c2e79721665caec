#include "rheometer/plates.hpp"

#include <cmath>

#include "contact/restitution.hpp"
#include "core/errors.hpp"

namespace granrheo::rheometer {

using core::Vec3;

Plates::Plates(const ShearCell& cell, const contact::Material& material, bool frictional)
    : cell_(cell),
      effective_modulus_(material.effective_modulus()),
      effective_shear_modulus_(material.effective_shear_modulus()),
      alpha_(contact::damping_factor_from_restitution(material.restitution)),
      tangential_ratio_(material.tangential_damping_ratio),
      frictional_(frictional) {}

void Plates::refresh(const core::Particles& p, const core::PairList& list, std::size_t builds) {
  if (builds == builds_seen_) return;
  builds_seen_ = builds;
  bottom_.clear();
  top_.clear();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Body b = cell_.body_of(p.id[i]);
    if (b == Body::bottom_plate) bottom_.push_back(static_cast<std::uint32_t>(i));
    if (b == Body::top_plate) top_.push_back(static_cast<std::uint32_t>(i));
  }
  top_pair_i_.clear();
  top_pair_j_.clear();
  top_pair_k_.clear();
  const auto& owner = list.owner();
  const auto& nbr = list.neighbour();
  for (std::size_t k = 0; k < nbr.size(); ++k) {
    const bool ti = cell_.body_of(p.id[owner[k]]) == Body::top_plate;
    const bool tj = cell_.body_of(p.id[nbr[k]]) == Body::top_plate;
    if (ti == tj) continue;  // frozen-frozen pairs are not listed; free-free do not touch the plate
    top_pair_i_.push_back(ti ? owner[k] : nbr[k]);  // the plate grain first
    top_pair_j_.push_back(ti ? nbr[k] : owner[k]);
    top_pair_k_.push_back(static_cast<std::uint32_t>(k));
  }
}

Vec3 Plates::force(const core::Particles& p, Body plate) const {
  Vec3 f{};
  for (std::uint32_t i : plate == Body::top_plate ? top_ : bottom_) f += p.force[i];
  return f;
}

void Plates::set_velocity(core::Particles& p, Body plate, const Vec3& v) const {
  for (std::uint32_t i : plate == Body::top_plate ? top_ : bottom_) p.velocity[i] = v;
}

namespace {

// The layer's response along axis A (0: x, 2: z). A template, so that n_A^2 is computed from
// the named component as before the axis existed: indexing it at run time let the compiler
// contract the sums differently, which changed the pressure servo's results at round-off.
template <int A>
LayerResponse response_along(const core::Particles& p, const core::Box& box, double force,
                             const std::vector<std::uint32_t>& pair_i, const std::vector<std::uint32_t>& pair_j,
                             const std::vector<std::uint32_t>& pair_k, const std::uint8_t* touching,
                             double effective_modulus, double effective_shear_modulus, double alpha,
                             double tangential_ratio, bool frictional) {
  LayerResponse r;
  r.force = force;
  for (std::size_t k = 0; k < pair_i.size(); ++k) {
    if (touching && !touching[pair_k[k]]) continue;  // apart at the last evaluation, and still
    const std::uint32_t i = pair_i[k], j = pair_j[k];
    const Vec3 d = box.minimum_image(p.position[i] - p.position[j]);
    const double dist = norm(d), rsum = p.radius[i] + p.radius[j];
    if (dist >= rsum) continue;
    const double delta = rsum - dist;
    const double r_eff = p.radius[i] * p.radius[j] / rsum;
    const double a = std::sqrt(r_eff * delta);
    const double component = A == 0 ? d.x : d.z;
    const double nz2 = component * component / (dist * dist);  // n_A^2
    const double kn = 2.0 * effective_modulus * a;  // dF_ne/d delta
    const double eta_n = alpha * std::sqrt(p.mass[j] * 4.0 / 3.0 * effective_modulus * a);
    r.stiffness += kn * nz2;
    r.damping += eta_n * nz2;
    if (frictional) {
      r.stiffness += 8.0 * effective_shear_modulus * a * (1.0 - nz2);
      r.damping += tangential_ratio * eta_n * (1.0 - nz2);
    }
  }
  return r;
}

}  // namespace

LayerResponse Plates::top_response(const core::Particles& p, const core::Box& box, double force, int axis,
                                   const std::uint8_t* touching) const {
  require(axis == 0 || axis == 2, "layer response axis", axis, "0 (x) or 2 (z)");
  const auto along = axis == 0 ? response_along<0> : response_along<2>;
  return along(p, box, force, top_pair_i_, top_pair_j_, top_pair_k_, touching, effective_modulus_,
               effective_shear_modulus_, alpha_, tangential_ratio_, frictional_);
}

}  // namespace granrheo::rheometer
