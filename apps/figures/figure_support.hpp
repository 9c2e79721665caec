#pragma once
// What every figure app shares: its presets (which cell, strain and ranges), the base scene it
// writes beside its sweep, and reading the steady state of each point back.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "apps/figures/figure_data.hpp"
#include "apps/sweep/sweep_spec.hpp"
#include "meanfield/fit_uncertainty.hpp"
#include "meanfield/force_statistics_set.hpp"
#include "meanfield/mean_field_model.hpp"
#include "meanfield/rheology_set.hpp"
#include "rheometer/run_file.hpp"
#include "rheometer/scene.hpp"

namespace granrheo::apps {

/// A figure's preset: smoke (seconds, in CI: a 6 d cell), quick (the 10 d cell, a few hours for
/// all five on 2 cores), paper (the paper's 20 d cell and ranges, for a cluster).
enum class FigurePreset { smoke, quick, paper };
FigurePreset parse_preset(const std::string& name);
std::string preset_name(FigurePreset p);

/// The scene every point of a figure starts from: grains and material of the paper (d = 1 mm,
/// rho_p = 2500 kg/m^3, E = 1e7 Pa, nu = 0.3, e = 0.2), the preset's cell and strain, imposed
/// pressure P = 1000 Pa at I = 0.1 with mu_p = 0.5; points override what they vary.
std::string base_scene_toml(FigurePreset p);

/// What a figure runs: its base scene and sweep (TOML, written to DIR/base.toml and
/// DIR/sweep.toml so that `granrheo sweep DIR/sweep.toml` reruns it).
struct FigurePlan {
  std::string base_scene;
  std::string sweep;  ///< without `scene` and `output`, which the app sets
};

/// One finished point: its scene as it ran and its steady state.
struct PointResult {
  const SweepPoint* point = nullptr;
  rheometer::Scene scene;
  rheometer::RunRecord record;
  double value(const std::string& name) const;  ///< mean of a steady value (NaN if absent)
  double error(const std::string& name) const;  ///< its standard error (NaN if absent)
};

/// The finished points of the sweep, in point order (failed and missing ones left out).
std::vector<PointResult> finished_points(const SweepSpec& spec);

/// The name of the sub-sweep ([[sweeps]]) a point belongs to ("" at the top level).
std::string sub_sweep_of(const SweepPoint& point);

/// The mean field of the figures' tanh law (mu_1 = 0.2, mu_2 = 0.7, S*/F* = 0.1) with the
/// paper's Coulombian fits, in units of F* (F* = 1 N: the force ratio is x itself).
meanfield::MeanFieldModel paper_tanh_mean_field();

/// The cell's own measurements a figure draws its second mean field from: fig4's fitted
/// Coulombian laws (rheology.toml) and fig5's force statistics (forces.toml), found in the
/// figure's own folder or given by --rheology / --forces.
struct FigureInputs {
  std::optional<meanfield::RheologySet> rheology;
  std::optional<meanfield::ForceStatisticsSet> forces;
  std::string rheology_path, forces_path;

  /// Reads --rheology/--forces when given, else DIR/rheology.toml and DIR/forces.toml, else
  /// those of the default folders beside DIR (../fig4_PRESET/, ../fig5_PRESET/), when present.
  static FigureInputs find(const std::string& dir, const std::string& preset, const std::string& rheology_path,
                           const std::string& forces_path);
  /// The figures' tanh law with the own laws (and the measured forces when present); none
  /// without own laws.
  std::optional<meanfield::MeanFieldModel> own_tanh_mean_field() const;
  /// "own mean field (fig4 quick laws, fig5 quick forces)" for legends and findings.
  std::string own_label() const;
};

/// phi_DST and Gamma_c of the figures' tanh law for rigid grains and for soft grains at
/// F*/(E d^2) = force_over_modulus, with errors from the own laws' and forces' covariance:
/// values and errors in the order rigid phi_DST, rigid Gamma_c, soft phi_DST, soft Gamma_c.
/// Needs own laws (InputError otherwise).
meanfield::PropagatedValues own_tanh_onsets(const FigureInputs& inputs, double force_over_modulus);

/// One line of findings: the own mean field's onsets beside the paper's mean field's.
std::string own_onset_finding(const FigureInputs& inputs, double force_over_modulus);

/// Numbers as the inside of a TOML array: "0.1, 0.2, 0.5".
std::string toml_list(const std::vector<double>& values);

/// The --set items (quoted, comma-separated, for a sweep's `set = [...]`) that stop a figure's
/// run at `target` relative error (run.target_relative_error) after at least 10 steady strain
/// units: over 4-6 units the block-averaging error of phi at I <= 0.02 came out 3 times too
/// small (the paper cell's fig4, docs/figures.md).
std::string target_error_sets(double target);

/// "x = 0.1 +- 0.01" with `digits` significant digits.
std::string with_error(double value, double error, int digits = 3);

/// Values at evenly spaced logarithms in [lo, hi].
std::vector<double> log_space(double lo, double hi, int n);

}  // namespace granrheo::apps
