#include "rheometer/observables.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "rheometer/slab_volume.hpp"

namespace granrheo::rheometer {

using core::Vec3;

namespace {

// Fraction of the branch segment between heights za and zb that lies in [z1, z2].
double segment_fraction(double za, double zb, double z1, double z2) {
  const double lo = std::min(za, zb), hi = std::max(za, zb);
  if (hi - lo <= 0.0) return (lo >= z1 && lo <= z2) ? 1.0 : 0.0;
  return std::max(0.0, std::min(hi, z2) - std::max(lo, z1)) / (hi - lo);
}

void add_outer(std::array<double, 6>& s, const Vec3& a, const Vec3& b, double w) {
  s[xx] += w * a.x * b.x;
  s[yy] += w * a.y * b.y;
  s[zz] += w * a.z * b.z;
  s[xy] += w * 0.5 * (a.x * b.y + a.y * b.x);
  s[xz] += w * 0.5 * (a.x * b.z + a.z * b.x);
  s[yz] += w * 0.5 * (a.y * b.z + a.z * b.y);
}

}  // namespace

BulkSample measure_bulk(const core::Particles& p, const ShearCell& cell, const LayerSlab& slab,
                        const std::vector<std::vector<core::ContactForce>>& contacts, int bins) {
  BulkSample s;
  const double z1 = slab.central_low(), z2 = slab.central_high();
  const double volume = cell.area * (z2 - z1);

  // Shear rate: least squares of v_x against z over the free grains of the central region.
  double n = 0.0, mz = 0.0, mv = 0.0, szz = 0.0, szv = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double z = p.position[i].z;
    if (p.frozen[i] || z < z1 || z > z2) continue;
    const double v = p.velocity[i].x;
    n += 1.0;
    const double dz = z - mz, dv = v - mv;  // Welford update
    mz += dz / n;
    mv += dv / n;
    szz += dz * (z - mz);
    szv += dz * (v - mv);
  }
  s.shear_rate = szz > 0.0 ? szv / szz : 0.0;
  const double offset_at_mean = mv;
  s.velocity_offset = offset_at_mean - s.shear_rate * (mz - slab.bottom);

  // Volume fractions and profiles; kinetic stress from the fluctuations about the fit.
  const int nb = std::max(bins, 1);
  const double h = slab.top - slab.bottom, bw = h / nb;
  std::vector<double> solid(static_cast<std::size_t>(nb), 0.0), vsum(solid), count(solid);
  double central_solid = 0.0;
  std::size_t free_grains = 0;
  // A Lees-Edwards cell is periodic along z: a grain across a face fills bins on both sides.
  const double images[3] = {0.0, -h, h};
  const int image_count = cell.lees_edwards ? 3 : 1;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = p.radius[i];
    for (int k = 0; k < image_count; ++k) {
      const double z = p.position[i].z + images[k];
      if (z + r < slab.bottom || z - r > slab.top) continue;
      central_solid += sphere_slab_volume(z, r, z1, z2);
      const int first = std::clamp(static_cast<int>(std::floor((z - r - slab.bottom) / bw)), 0, nb - 1);
      const int last = std::clamp(static_cast<int>(std::floor((z + r - slab.bottom) / bw)), 0, nb - 1);
      for (int b = first; b <= last; ++b)
        solid[static_cast<std::size_t>(b)] +=
            sphere_slab_volume(z, r, slab.bottom + b * bw, slab.bottom + (b + 1) * bw);
    }
    const double z = p.position[i].z;
    if (p.frozen[i]) continue;
    ++free_grains;
    const int b = static_cast<int>(std::floor((z - slab.bottom) / bw));
    if (b >= 0 && b < nb) {
      vsum[static_cast<std::size_t>(b)] += p.velocity[i].x;
      count[static_cast<std::size_t>(b)] += 1.0;
    }
    if (z >= z1 && z <= z2) {
      Vec3 v = p.velocity[i];
      v.x -= s.velocity_offset + s.shear_rate * (z - slab.bottom);
      add_outer(s.kinetic_stress, v, v, p.mass[i] / volume);
    }
  }
  s.volume_fraction = central_solid / volume;
  s.velocity_x.resize(static_cast<std::size_t>(nb));
  s.volume_fraction_bins.resize(static_cast<std::size_t>(nb));
  for (std::size_t b = 0; b < solid.size(); ++b) {
    s.volume_fraction_bins[b] = solid[b] / (cell.area * bw);
    s.velocity_x[b] = count[b] > 0.0 ? vsum[b] / count[b] : std::numeric_limits<double>::quiet_NaN();
  }

  ContactStress c{s.kinetic_stress, 0.0};  // the contacts' part added to the kinetic one
  for (const auto& list : contacts) add_contact_stress(c, p, cell, slab, list);
  s.stress = c.stress;
  s.contacts_per_grain = free_grains > 0 ? c.free_ends / static_cast<double>(free_grains) : 0.0;
  return s;
}

ContactStress contact_stress(const core::Particles& p, const ShearCell& cell, const LayerSlab& slab,
                             const std::vector<core::ContactForce>& contacts) {
  ContactStress out;
  add_contact_stress(out, p, cell, slab, contacts);
  return out;
}

void add_contact_stress(ContactStress& out, const core::Particles& p, const ShearCell& cell, const LayerSlab& slab,
                        const std::vector<core::ContactForce>& contacts) {
  // Each branch vector weighted by the fraction of it inside the central region.
  const double z1 = slab.central_low(), z2 = slab.central_high();
  const double volume = cell.area * (z2 - z1);
  for (const core::ContactForce& c : contacts) {
    out.free_ends += (p.frozen[c.i] ? 0.0 : 1.0) + (p.frozen[c.j] ? 0.0 : 1.0);
    const double w = segment_fraction(p.position[c.i].z, p.position[c.j].z, z1, z2);
    if (w > 0.0) add_outer(out.stress, c.force, c.branch, w / volume);
  }
}

void add_collision_stress(BulkSample& s, const ShearCell& cell, const LayerSlab& slab,
                          const std::vector<core::CollisionRecord>& collisions, double window) {
  const double z1 = slab.central_low(), z2 = slab.central_high();
  const double scale = 1.0 / (cell.area * (z2 - z1) * window);
  for (const core::CollisionRecord& c : collisions) {
    // In a Lees-Edwards cell every collision is inside (the branch may cross a face).
    const double w = cell.lees_edwards ? 1.0 : segment_fraction(c.zi, c.zj, z1, z2);
    if (w > 0.0) add_outer(s.stress, c.impulse, c.branch, w * scale);
  }
}

}  // namespace granrheo::rheometer
