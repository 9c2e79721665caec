#include "core/particles.hpp"

#include <numbers>

#include "core/errors.hpp"

namespace granrheo::core {

std::size_t Particles::add(const Vec3& x, double r, double density, const Vec3& v,
                           const Vec3& omega) {
  require(r > 0.0, "grain radius", r, "> 0 m");
  require(density > 0.0, "grain density", density, "> 0 kg/m^3");
  const double m = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  position.push_back(x);
  velocity.push_back(v);
  angular_velocity.push_back(omega);
  force.push_back({});
  torque.push_back({});
  radius.push_back(r);
  mass.push_back(m);
  inv_mass.push_back(1.0 / m);
  inv_inertia.push_back(1.0 / (0.4 * m * r * r));  // solid sphere I = 2/5 m R^2
  frozen.push_back(0);
  id.push_back(static_cast<std::uint32_t>(id.size()));
  image.push_back({0, 0, 0});
  return position.size() - 1;
}

void Particles::reserve(std::size_t n) {
  for (auto* v : {&position, &velocity, &angular_velocity, &force, &torque}) v->reserve(n);
  for (auto* v : {&radius, &inv_mass, &inv_inertia, &mass}) v->reserve(n);
  frozen.reserve(n);
  id.reserve(n);
  image.reserve(n);
}

void Particles::freeze(std::size_t i) {
  frozen[i] = 1;
  inv_mass[i] = 0.0;
  inv_inertia[i] = 0.0;
}

namespace {
template <class T>
void apply_order(std::vector<T>& a, const std::vector<std::uint32_t>& order) {
  std::vector<T> out(a.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = a[order[k]];
  a.swap(out);
}
}  // namespace

void Particles::permute(const std::vector<std::uint32_t>& order) {
  apply_order(position, order);
  apply_order(velocity, order);
  apply_order(angular_velocity, order);
  apply_order(force, order);
  apply_order(torque, order);
  apply_order(radius, order);
  apply_order(inv_mass, order);
  apply_order(inv_inertia, order);
  apply_order(mass, order);
  apply_order(frozen, order);
  apply_order(id, order);
  apply_order(image, order);
}

std::size_t Particles::bytes() const {
  return (position.capacity() + velocity.capacity() + angular_velocity.capacity() +
          force.capacity() + torque.capacity()) * sizeof(Vec3) +
         (radius.capacity() + inv_mass.capacity() + inv_inertia.capacity() + mass.capacity()) *
             sizeof(double) +
         frozen.capacity() + id.capacity() * sizeof(std::uint32_t) +
         image.capacity() * sizeof(std::array<int, 3>);
}

Vec3 Particles::linear_momentum() const {
  Vec3 p{};
  for (std::size_t i = 0; i < size(); ++i)
    if (!frozen[i]) p += mass[i] * velocity[i];
  return p;
}

Vec3 Particles::angular_momentum(const std::array<double, 3>& L) const {
  Vec3 total{};
  for (std::size_t i = 0; i < size(); ++i) {
    if (frozen[i]) continue;
    const Vec3 r{position[i].x + image[i][0] * L[0], position[i].y + image[i][1] * L[1],
                 position[i].z + image[i][2] * L[2]};
    total += mass[i] * cross(r, velocity[i]);
    total += (0.4 * mass[i] * radius[i] * radius[i]) * angular_velocity[i];
  }
  return total;
}

double Particles::kinetic_energy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < size(); ++i) {
    if (frozen[i]) continue;
    e += 0.5 * mass[i] * norm2(velocity[i]);
    e += 0.5 * (0.4 * mass[i] * radius[i] * radius[i]) * norm2(angular_velocity[i]);
  }
  return e;
}

}  // namespace granrheo::core
