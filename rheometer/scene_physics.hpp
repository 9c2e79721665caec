#pragma once
// What a scene's keys mean for the physics of a run: the contact model's friction and
// material, the time step, the imposed shear rate.
#include "contact/model_choice.hpp"
#include "rheometer/scene.hpp"

namespace granrheo::rheometer {

/// The scene's material with the grains' density (the scene keeps density under [grains]).
contact::Material scene_material(const Scene& scene);
/// [s] the DEM time step: time.time_step, or time.dt_fraction of the Rayleigh time of the
/// smallest grain.
double scene_time_step(const Scene& scene);
/// [1/s] the shear rate a scene imposes at gap h [m]: drive.rate_value as a shear rate, a top
/// velocity / h, or an inertial number at drive.pressure (I sqrt(P/rho) / d); under imposed
/// shear stress the rate the servoed plate starts at.
double imposed_shear_rate(const Scene& scene, double gap);

}  // namespace granrheo::rheometer
