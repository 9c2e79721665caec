#pragma once
// Instantaneous observables of the shear cell (SPEC §4), measured at one sample:
// bulk stress tensor of the central region, volume fractions with exact sphere-slab volumes,
// shear rate from the velocity profile, profiles v_x(z) and phi(z), contacts per grain.
#include <array>
#include <vector>

#include "core/box.hpp"
#include "core/particles.hpp"
#include "core/event_driven_engine.hpp"
#include "core/soft_sphere_engine.hpp"
#include "rheometer/shear_cell.hpp"

namespace granrheo::rheometer {

/// The layer between the plates' inner planes at this sample, and its central region.
struct LayerSlab {
  double bottom = 0.0, top = 0.0;   ///< [m] inner planes
  double exclusion = 0.0;           ///< [m] excluded next to each plate
  double central_low() const { return bottom + exclusion; }
  double central_high() const { return top - exclusion; }
};

struct BulkSample {
  /// [Pa] sigma = (1/V) sum_c f_c (x) l_c + (1/V) sum m v' (x) v' over the central region,
  /// compression positive; components xx, yy, zz, xy, xz, yz.
  std::array<double, 6> stress{};
  std::array<double, 6> kinetic_stress{};  ///< [Pa] the kinetic part alone
  double volume_fraction = 0.0;            ///< [-] central region, exact sphere-slab volumes
  double shear_rate = 0.0;                 ///< [1/s] slope of v_x(z) over free grains in the central region
  double velocity_offset = 0.0;            ///< [m/s] v_x of that fit at the bottom plane
  double contacts_per_grain = 0.0;         ///< [-] Z of free grains (plate contacts count once)
  std::vector<double> velocity_x;          ///< [m/s] mean v_x of free grains per bin (NaN if empty)
  std::vector<double> volume_fraction_bins;  ///< [-] per bin
};

/// Measures one sample. `contacts` are the engine's recorded contacts of the last force
/// evaluation (branch and force per contact); `bins` splits [bottom, top] evenly.
BulkSample measure_bulk(const core::Particles& p, const ShearCell& cell, const LayerSlab& slab,
                        const std::vector<std::vector<core::ContactForce>>& contacts, int bins);

/// The contact part of the bulk stress, (1/V) sum_c w f_c (x) l_c over the central region
/// (each branch weighted by the fraction w of it inside), and the contacts' free-grain ends.
struct ContactStress {
  std::array<double, 6> stress{};  ///< [Pa] compression positive, as BulkSample::stress
  double free_ends = 0.0;          ///< ends of the contacts on free grains
};
ContactStress contact_stress(const core::Particles& p, const ShearCell& cell, const LayerSlab& slab,
                             const std::vector<core::ContactForce>& contacts);
/// The same added to `out`, contact by contact (measure_bulk starts it from the kinetic part).
void add_contact_stress(ContactStress& out, const core::Particles& p, const ShearCell& cell, const LayerSlab& slab,
                        const std::vector<core::ContactForce>& contacts);

/// Adds the collisional stress of the rigid engine to a sample measured with no contacts:
/// sigma += (1/(V T)) sum_collisions w J (x) l over the central region, each branch l weighted
/// by the fraction w of it inside the region at the collision, T [s] the window the collisions
/// were recorded in.
void add_collision_stress(BulkSample& s, const ShearCell& cell, const LayerSlab& slab,
                          const std::vector<core::CollisionRecord>& collisions, double window);

/// Index of stress components in BulkSample::stress.
enum StressComponent { xx = 0, yy = 1, zz = 2, xy = 3, xz = 4, yz = 5 };

}  // namespace granrheo::rheometer
