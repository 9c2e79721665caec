#pragma once
// Structure-of-arrays state of all grains. Frozen grains (wall/plate grains) have zero
// inverse mass and inertia: forces do not move them; they drift at their set velocity.
#include <array>
#include <cstdint>
#include <vector>

#include "core/errors.hpp"
#include "core/vec3.hpp"

namespace granrheo::core {

class Particles {
 public:
  std::vector<Vec3> position;          ///< [m], wrapped into the box at list builds
  std::vector<Vec3> velocity;          ///< [m/s]
  std::vector<Vec3> angular_velocity;  ///< [rad/s]
  std::vector<Vec3> force;             ///< [N], total contact force of the last evaluation
  std::vector<Vec3> torque;            ///< [N m]
  std::vector<double> radius;          ///< [m]
  std::vector<double> inv_mass;        ///< [1/kg], 0 for frozen grains
  std::vector<double> inv_inertia;     ///< [1/(kg m^2)], 0 for frozen grains
  std::vector<double> mass;            ///< [kg], the grain's own mass even when frozen
  std::vector<std::uint8_t> frozen;    ///< 1 for wall/plate grains
  std::vector<std::uint32_t> id;       ///< persistent tag, unchanged by re-sorting
  std::vector<std::array<int, 3>> image;  ///< periodic images crossed (unwrapped = x + image L)

  std::size_t size() const { return position.size(); }

  /// Adds a grain of radius [m] and density [kg/m^3]; returns its index.
  std::size_t add(const Vec3& x, double radius, double density, const Vec3& v = {},
                  const Vec3& omega = {});
  /// Room for n grains in every array (avoids the growth slack of repeated add()).
  void reserve(std::size_t n);
  /// Makes grain i frozen: infinite mass and inertia, moved only by its own velocity.
  void freeze(std::size_t i);

  /// Reorders all arrays so that new index k holds old grain order[k].
  void permute(const std::vector<std::uint32_t>& order);

  /// Bytes held by the arrays (capacity), for memory reports.
  std::size_t bytes() const;

  /// Saves or loads every array (Archive: rheometer/checkpoint_archive.hpp); a load checks
  /// that all arrays have the grain count.
  template <class Archive>
  void serialize(Archive& ar);

  Vec3 linear_momentum() const;                       ///< [kg m/s], free grains only
  /// [kg m^2/s] orbital (unwrapped positions) plus spin, free grains only.
  Vec3 angular_momentum(const std::array<double, 3>& box_lengths) const;
  double kinetic_energy() const;                      ///< [J] translation + rotation
};

template <class Archive>
void Particles::serialize(Archive& ar) {
  ar("position", position);
  ar("velocity", velocity);
  ar("angular_velocity", angular_velocity);
  ar("force", force);
  ar("torque", torque);
  ar("radius", radius);
  ar("inv_mass", inv_mass);
  ar("inv_inertia", inv_inertia);
  ar("mass", mass);
  ar("frozen", frozen);
  ar("id", id);
  ar("image", image);
  if constexpr (Archive::loading) {
    const std::size_t n = position.size();
    for (std::size_t s : {velocity.size(), angular_velocity.size(), force.size(), torque.size(),
                          radius.size(), inv_mass.size(), inv_inertia.size(), mass.size(),
                          frozen.size(), id.size(), image.size()})
      if (s != n) throw InputError("checkpoint: the grain arrays have different lengths (damaged file)");
  }
}

}  // namespace granrheo::core
