#pragma once
// Vertical motion of the top plate under imposed pressure (SPEC §3): a small ODE
//   M_w z'' = F_z(z, z') - P Lx Ly - c z'
// integrated over each DEM step with SUNDIALS CVODE. The grains' force F_z is held from the
// last force evaluation and corrected to first order in the plate's own motion during the
// step by the layer's stiffness k = -dF_z/dz and damping c_l = -dF_z/dz' measured on the
// current contacts:
//   F_z(z, z') ~ F_held - k (z - z_0) - c_l (z' - z'_0).
// With that term the ODE is stiff when the plate is light or the grains are hard (the rigid
// limit): BDF with the exact Jacobian stays stable at any stiffness, explicit updates do not.
#include <memory>

#include "rheometer/scene.hpp"

namespace granrheo::rheometer {

/// What the layer does to the plate at the start of a step.
struct LayerResponse {
  double force = 0.0;      ///< [N] F_held, the grains' force on the plate along +z
  double stiffness = 0.0;  ///< [N/m] k = -dF_z/dz, >= 0
  double damping = 0.0;    ///< [N s/m] c_l = -dF_z/dz', >= 0
};

class WallServo {
 public:
  /// mass [kg] M_w, load [N] P Lx Ly pushing down, damping [N s/m] c; z [m], v [m/s] at
  /// start; length_scale [m] sets the absolute tolerance floor (rtol * length_scale).
  WallServo(ServoIntegrator integrator, double mass, double load, double damping, double z,
            double v, double relative_tolerance, double length_scale, bool use_layer_response);
  ~WallServo();
  WallServo(const WallServo&) = delete;
  WallServo& operator=(const WallServo&) = delete;

  /// Advances the plate by dt [s]; throws SimulationError if the integrator fails or the
  /// state stops being finite.
  void advance(double dt, const LayerResponse& layer);

  double position() const { return z_; }  ///< [m]
  double velocity() const { return v_; }  ///< [m/s]
  /// Right-hand-side evaluations so far (cost of the servo).
  long rhs_evaluations() const;
  ServoIntegrator integrator() const { return integrator_; }
  /// Saves or loads the plate's state (CVODE restarts from it at every step, so z, z' and the
  /// counter are the whole state).
  template <class Archive>
  void serialize(Archive& ar) {
    ar("z", z_);
    ar("v", v_);
    ar("evaluations", evaluations_);
  }

 private:
  struct Cvode;  // SUNDIALS objects, absent for the explicit update
  ServoIntegrator integrator_;
  double mass_, load_, damping_;
  bool use_layer_;
  double z_, v_;
  double rtol_, length_scale_;
  long evaluations_ = 0;
  std::unique_ptr<Cvode> cvode_;
};

}  // namespace granrheo::rheometer
