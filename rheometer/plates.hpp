#pragma once
// The two rough plates as rigid bodies made of frozen grains: which array slots hold their
// grains (refreshed after re-sorting), their total force, their common velocity, and the
// layer's stiffness and damping as felt by the top plate (for the servo, SPEC §3).
#include <vector>

#include "contact/material.hpp"
#include "core/neighbor_list.hpp"
#include "core/particles.hpp"
#include "rheometer/shear_cell.hpp"
#include "rheometer/wall_servo.hpp"

namespace granrheo::rheometer {

class Plates {
 public:
  Plates(const ShearCell& cell, const contact::Material& material, bool frictional);

  /// Re-reads the plates' slots and the list entries that touch the top plate; call after
  /// every neighbour-list build (`builds` is the list's build counter, a no-op if unchanged).
  void refresh(const core::Particles& p, const core::PairList& list, std::size_t builds);

  /// The next refresh() re-reads everything (after the grains were replaced, e.g. loaded).
  void invalidate() { builds_seen_ = static_cast<std::size_t>(-1); }

  /// [N] sum of the grains' contact forces on one plate (after a force evaluation).
  core::Vec3 force(const core::Particles& p, Body plate) const;
  /// Sets the velocity of every grain of a plate [m/s].
  void set_velocity(core::Particles& p, Body plate, const core::Vec3& v) const;

  /// Stiffness -dF_a/da and damping -dF_a/da' of the contacts on the top plate along axis a
  /// (2: z, the pressure servo; 0: x, the shear-stress servo): Hertz tangent stiffness 2 E* a
  /// along n_a^2, Mindlin 8 G* a across it; with the held force F_a. `touching`: the list's
  /// flags of the last force evaluation (the positions since), if the model keeps them; then
  /// only the entries flagged are visited (the others are apart), else all.
  LayerResponse top_response(const core::Particles& p, const core::Box& box, double force, int axis = 2,
                             const std::uint8_t* touching = nullptr) const;

 private:
  const ShearCell& cell_;
  double effective_modulus_, effective_shear_modulus_, alpha_, tangential_ratio_;
  bool frictional_;
  std::size_t builds_seen_ = static_cast<std::size_t>(-1);
  std::vector<std::uint32_t> bottom_, top_;
  std::vector<std::uint32_t> top_pair_i_, top_pair_j_;  // list entries with a top-plate grain
  std::vector<std::uint32_t> top_pair_k_;               // and their slots in the list
};

}  // namespace granrheo::rheometer
