#pragma once
// Shared checks of the hard-case suite (SPEC §8). "Stable" means: no NaN or Inf anywhere in
// the state, energy and overlap bounded, and where a limit is exceeded a SimulationError
// whose message names the grain, the contact and the value, instead of garbage.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "core/errors.hpp"
#include "core/particles.hpp"
#include "rheometer/scene.hpp"
#include "rheometer/shear_run.hpp"
#include "support/error_message.hpp"

namespace granrheo::testing {

/// Every position, velocity and spin of `p` is finite.
inline bool state_is_finite(const core::Particles& p) {
  for (std::size_t i = 0; i < p.size(); ++i)
    for (int a = 0; a < 3; ++a)
      if (!std::isfinite(p.position[i][a]) || !std::isfinite(p.velocity[i][a]) ||
          !std::isfinite(p.angular_velocity[i][a]))
        return false;
  return true;
}

/// The message of the SimulationError that f throws, or "no error".
inline std::string diagnostic_of(const auto& f) { return message_of<SimulationError>(f); }

/// The largest contact overlap of a run, as a fraction of the smaller diameter: the maximum
/// over its samples of the time series column max_overlap_fraction.
inline double largest_overlap(const rheometer::RunOutcome& r) {
  const auto& s = r.record.series;
  for (std::size_t c = 0; c < s.names.size(); ++c)
    if (s.names[c] == "max_overlap_fraction") {
      double worst = 0.0;
      for (double v : s.columns[c]) worst = std::max(worst, v);
      return worst;
    }
  return std::nan("");
}

/// The quick preset (10 d cube, ~1000 free grains, E = 1e7 Pa) with `body` appended.
inline rheometer::Scene quick_scene(const std::string& body) {
  return rheometer::parse_scene("preset = \"quick\"\n" + body, "hard-case scene");
}

}  // namespace granrheo::testing
