#pragma once
// What every figure app shares: its presets (which cell, strain and ranges), the base scene it
// writes beside its sweep, and reading the steady state of each point back.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "apps/figures/figure_data.hpp"
#include "apps/sweep/sweep_spec.hpp"
#include "meanfield/mean_field_model.hpp"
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

/// Numbers as the inside of a TOML array: "0.1, 0.2, 0.5".
std::string toml_list(const std::vector<double>& values);

/// "x = 0.1 +- 0.01" with `digits` significant digits.
std::string with_error(double value, double error, int digits = 3);

/// Values at evenly spaced logarithms in [lo, hi].
std::vector<double> log_space(double lo, double hi, int n);

}  // namespace granrheo::apps
