#pragma once
// The figure apps: each plans its sweep for a preset and turns the finished points into the
// figure's data (panels, series, findings). granrheo figure NAME runs them.
#include <string>
#include <vector>

#include "apps/figures/figure_data.hpp"
#include "apps/figures/figure_support.hpp"
#include "apps/sweep/sweep_spec.hpp"

namespace granrheo::apps {

/// Runs the preliminary sweeps a figure needs before it can plan its own (e.g. fig3's
/// calibration of the bulk against the global volume fraction), in DIR/NAME/, reusing
/// finished points like any sweep.
class FigureStages {
 public:
  virtual ~FigureStages() = default;
  /// The stage's sweep after running it (with --estimate: after estimating it, so its points
  /// may be missing; the plan must then fall back to a default).
  virtual SweepSpec run(const std::string& name, const FigurePlan& plan) = 0;
};

struct FigureApp {
  std::string name;
  std::string summary;  ///< one line for --help
  FigurePlan (*plan)(FigurePreset, FigureStages&);
  /// The figure from its finished points, and the cell's own fits where a figure draws them.
  FigureData (*build)(const SweepSpec&, FigurePreset, const FigureInputs&);
  /// Draws the cell's own mean field (fig4's and fig5's files) beside the paper's.
  bool own_mean_field = false;
};

/// fig1: mu_p(Fn) of Eq. (1) and a snapshot of the shear cell.
FigurePlan fig1_plan(FigurePreset p, FigureStages&);
FigureData fig1_build(const SweepSpec& spec, FigurePreset p, const FigureInputs& inputs);
/// fig2: pressure-imposed mu(I) and phi(I), constant mu_p and the tanh law at several F*/(P d^2).
FigurePlan fig2_plan(FigurePreset p, FigureStages&);
FigureData fig2_build(const SweepSpec& spec, FigurePreset p, const FigureInputs& inputs);
/// fig4: constant mu_p from 0.05 to 0.9: mu(I), phi(I) and the fitted parameters against mu_p.
FigurePlan fig4_plan(FigurePreset p, FigureStages&);
FigureData fig4_build(const SweepSpec& spec, FigurePreset p, const FigureInputs& inputs);

/// fig3: volume-imposed P/(rho d^2 gammadot^2): the F*/(E d^2) family, its collapse against
/// gammadot d^2/sqrt(F*/rho_p), and S-shaped curves with up- and down-sweeps across DST.
FigurePlan fig3_plan(FigurePreset p, FigureStages& stages);
FigureData fig3_build(const SweepSpec& spec, FigurePreset p, const FigureInputs& inputs);

/// fig5: P(Fn), <Fn>/(P d^2) against I with Eq. (8), and P/E against the reduced rate with Eq. (9).
FigurePlan fig5_plan(FigurePreset p, FigureStages&);
FigureData fig5_build(const SweepSpec& spec, FigurePreset p, const FigureInputs& inputs);

/// s-curve (beyond the paper): rate-imposed up/down sweeps across DST at imposed volume, then
/// imposed shear stresses across their folds, on the middle branch, beside the mean field.
FigurePlan s_curve_plan(FigurePreset p, FigureStages& stages);
FigureData s_curve_build(const SweepSpec& spec, FigurePreset p, const FigureInputs& inputs);

/// dst-onset (beyond the paper): imposed shear stress at fixed volume over bulk phi 0.002
/// apart, the onset by a criterion that does not depend on the stress step, beside the paper's
/// mean field and the cell's own.
FigurePlan dst_onset_plan(FigurePreset p, FigureStages& stages);
FigureData dst_onset_build(const SweepSpec& spec, FigurePreset p, const FigureInputs& inputs);

const std::vector<FigureApp>& figure_apps();

}  // namespace granrheo::apps
