#pragma once
// Volume-imposed flow curves (seed paper Sec. V, Fig. 3b,c): at fixed phi, every branch of
// P/(rho_p d^2 gammadot^2) against Gamma = gammadot d^2 / sqrt(F*/rho_p), the folds where an
// S-shaped curve turns, and the stability of each point.
//
// A curve is traced at fixed pressure: s = ln(F*/(P d^2)) is the parameter, and each model
// solves a monotone one-dimensional root for the rate at that pressure. With x = F*/(P d^2):
// I = Gamma sqrt(x) and P/(rho_p d^2 gammadot^2) = 1/I^2.
#include <optional>
#include <string>
#include <vector>

namespace granrheo::meanfield {

/// A volume-imposed steady state.
struct FlowState {
  double shear_rate = 0.0;          ///< [-] Gamma = gammadot d^2 / sqrt(F*/rho_p)
  double pressure = 0.0;            ///< [-] P / (rho_p d^2 gammadot^2) = 1/I^2
  double shear_stress = 0.0;        ///< [-] tau / (rho_p d^2 gammadot^2) = mu/I^2 (Eq. 2)
  double inertial_number = 0.0;     ///< [-] I
  double force_ratio = 0.0;         ///< [-] x = F*/(P d^2); the pressure is P d^2/F* = 1/x
  double effective_friction = 0.0;  ///< [-] mu~_p (Eqs. 6-8)
};

/// The volume-imposed rheology at one phi, parametrised by the pressure.
class VolumeImposedModel {
 public:
  virtual ~VolumeImposedModel() = default;
  /// [-] the imposed volume fraction phi.
  virtual double volume_fraction() const = 0;
  /// The steady state at s = ln(F*/(P d^2)); nothing where no flowing state has that pressure.
  virtual std::optional<FlowState> state(double log_force_ratio) const = 0;
  /// d ln Gamma / d s along the curve (central difference of converged roots; NaN where a
  /// state is missing). As P d^2/F* = exp(-s), the pressure falls with the rate at fixed phi
  /// (the unstable, shear-weakening branch) exactly where this is > 0; folds are its zeros.
  double log_rate_slope(double log_force_ratio) const;
};

/// A point of a traced curve.
struct FlowPoint : FlowState {
  double log_rate_slope = 0.0;  ///< [-] d ln Gamma / d ln(F*/(P d^2))
  bool stable = true;           ///< dP/dGamma > 0 at fixed phi (false on folds: marginal)
  bool fold = false;            ///< turning point, d Gamma = 0
  int branch = 0;               ///< 0 at the low-pressure end, +1 past each fold
};

/// The folds are searched for over this Gamma range widened to at least [1e-4, 1e4].
struct FlowCurveOptions {
  double shear_rate_min = 1e-3;   ///< [-] Gamma range of the output points
  double shear_rate_max = 10.0;   ///< [-]
  int points = 200;               ///< output points, uniform in ln P, besides the folds
  double fold_resolution = 0.02;  ///< [-] step in s of the scan that brackets the folds
};

struct FlowCurve {
  double volume_fraction = 0.0;   ///< [-] phi
  std::vector<FlowPoint> points;  ///< by increasing pressure, folds included
  std::vector<FlowPoint> folds;   ///< all turning points, by increasing pressure (any Gamma)
  int branches = 0;               ///< folds + 1; 0 when nothing flows
  /// [-] P d^2/F* where the curve ends at high pressure (shear jamming: Gamma -> 0 there),
  /// if it ends.
  std::optional<double> jamming_pressure;
  double log_force_ratio_min = 0.0;  ///< s range that was scanned
  double log_force_ratio_max = 0.0;
  std::string note;  ///< why nothing flows, when points is empty
};

/// All branches of the flow curve of `model` in the Gamma range of `options`; folds located to
/// ~1e-8 in s by a bracketed root of d ln Gamma/ds.
FlowCurve trace_flow_curve(const VolumeImposedModel& model, const FlowCurveOptions& options = {});

/// Rate-imposed sweeps across an S-shaped curve: the jump up at the first fold (a maximum
/// of Gamma) and the jump down at the second (a minimum).
struct ShearThickeningJump {
  double shear_rate_up = 0.0;             ///< [-] Gamma_c of the up-sweep
  double pressure_before = 0.0;           ///< [-] P/(rho_p d^2 gammadot^2) at the fold
  std::optional<double> pressure_after;   ///< on the upper branch at Gamma_c; none: it jams
  std::optional<double> shear_rate_down;  ///< [-] Gamma of the down-sweep jump
  std::optional<double> pressure_down_before;  ///< [-] at the second fold
  std::optional<double> pressure_down_after;   ///< [-] on the lower branch
};

/// Nothing when the curve has no fold (continuous shear thickening).
std::optional<ShearThickeningJump> shear_thickening_jump(const VolumeImposedModel& model,
                                                         const FlowCurve& curve);

}  // namespace granrheo::meanfield
