#pragma once
// The knobs `granrheo accuracy` turns, one at a time (docs/accuracy.md): what each changes in
// the scene, its default values, and which value is the most accurate (the reference).
#include <string>
#include <vector>

#include "rheometer/scene.hpp"

namespace granrheo::apps {

enum class Knob { dt, stiffness, cell, strain, skin, cd_step };

/// "dt", "stiffness", "cell", "strain", "skin", "cd_step"; throws InputError naming --knob otherwise.
Knob parse_knob(const std::string& name);
std::string knob_name(Knob k);

struct KnobPoint {
  double value = 0.0;                  ///< as the user gives it (dt / t_R, E / P, L / d, strain, skin / d, gamma_dot h)
  std::string name;                    ///< of the sweep point
  std::vector<std::string> set, unset; ///< overrides of the base scene
  bool rigid = false;                  ///< the event-driven engine (the E -> infinity point)
};

struct KnobPlan {
  Knob knob = Knob::dt;
  std::string axis;           ///< label of the knob's values, with units
  std::string question;       ///< what the front answers
  std::vector<KnobPoint> points;
  std::size_t reference = 0;  ///< the most accurate point
  /// strain knob: one run to transient + the largest averaging strain, analysed on prefixes.
  double transient_strain = 0.0;
};

/// The default values of a knob (issue ranges: dt/t_R 0.02..0.3, E/P 1e2..1e5, L 8..30 d,
/// averaging strain 2.5..40, skin 0.05..0.5 d, contact dynamics' gamma_dot h 3e-4..3e-2).
std::vector<double> default_values(Knob k);

/// The points for `values` (empty: the defaults) on `scene`. Throws InputError naming --values
/// for a value the knob does not allow (e.g. dt/t_R outside (0, 0.5]).
KnobPlan plan_knob(Knob k, const rheometer::Scene& scene, std::vector<double> values);

}  // namespace granrheo::apps
