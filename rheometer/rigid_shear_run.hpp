#pragma once
// The shear cell of SPEC §3 in the rigid limit (SPEC §7): the same rough plates, made of the
// same frozen grains, at imposed volume, with the event-driven engine and Walton's collision
// rule. The stress is the collisional momentum transfer plus the kinetic part; the
// observables, steady state, error bars and result file are those of a soft run.
//
// Imposed pressure is not offered: a plate under a constant load between events would need
// its own parabolic trajectory in every collision prediction with its grains and a collision
// rule for a body of finite mass made of many grains (each plate-grain collision changes
// the velocity of the whole plate, invalidating every prediction of every grain near it).
// The rigid limit's pressure-imposed laws follow exactly from a volume sweep instead
// (SPEC §7): P = rho d^2 gamma_dot^2 f1(phi), tau = rho d^2 gamma_dot^2 f2(phi), so that
// I = f1(phi)^(-1/2) and mu = f2/f1 (meanfield/rigid_volume_imposed.hpp).
#include <functional>

#include "rheometer/shear_run.hpp"

namespace granrheo::rheometer {

/// Runs a volume-imposed scene with the event-driven engine. Throws InputError for a
/// pressure-imposed scene (with the reason and the alternative) and SimulationError for
/// inelastic collapse or a grain escaping through a plate.
/// With `control`, checkpoints as a soft run writes them (between samples, where the engine
/// is synchronized); with `resume`, continues from the checkpoint at control.path, bit for
/// bit.
RunOutcome run_rigid_shear_cell(const Scene& scene,
                                const std::function<void(const RunProgress&)>& progress = {},
                                const CheckpointControl& control = {}, bool resume = false);

/// [-] rho d^2 gamma_dot^2 / E, the scene's distance from the rigid limit at its imposed rate
/// (in volume mode an inertial number is taken at drive.pressure, as the soft run does).
double rigidity_number(const Scene& scene);

/// What `auto` expects each engine to cost on a volume-imposed scene (measured cost model).
struct RigidCostModel {
  double rigidity = 0.0;               ///< [-] rho d^2 gamma_dot^2 / E
  double soft_per_grain_strain = 0.0;  ///< [s] CPU per grain and unit strain, soft engine
  double rigid_per_grain_strain = 0.0; ///< [s] the same, rigid engine
  double crossover = 0.0;              ///< [-] rigidity below which the rigid engine is cheaper
};
RigidCostModel rigid_cost_model(const Scene& scene);

/// The engine `auto` picks, and a sentence saying why.
struct EngineChoice {
  EngineKind kind = EngineKind::soft;
  std::string reason;
};
EngineChoice choose_engine(const Scene& scene);

}  // namespace granrheo::rheometer
