#pragma once
// engine.kind = "auto": among the engines whose capability row accepts the scene
// (rheometer/engine_capabilities.hpp), the one the measured cost models expect to be cheapest.
#include <string>

#include "rheometer/scene.hpp"

namespace granrheo::rheometer {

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

/// [s] what contact dynamics is expected to cost per grain and unit strain on one core: its
/// CPU per grain and step (measured on the quick cell at the default tolerance, growing with
/// the step's strain as the sweeps do) over time.cd_strain_per_step. It does not depend on E.
double contact_dynamics_per_grain_strain(const Scene& scene);

/// The engine a scene runs with (engine.kind, or the choice of `auto`), and a sentence saying why.
struct EngineChoice {
  EngineKind kind = EngineKind::soft;
  std::string reason;
};
EngineChoice choose_engine(const Scene& scene);

}  // namespace granrheo::rheometer
