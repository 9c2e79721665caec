#pragma once
// Prefetches on against off inside one process, for the benches: two copies of one build
// run at once on a shared VM differ by up to ±20% (fixed when each process starts;
// docs/rigid.md), while the same state run with both settings alternated ranks a change of a
// few per cent. And the --prefetch option both benches take.
#include <algorithm>
#include <chrono>
#include <map>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/prefetch.hpp"

namespace granrheo::apps {

struct PrefetchComparison {
  double median = 0.0, lower_quartile = 0.0, upper_quartile = 0.0;  ///< speed on / speed off
};

/// 20 pairs of run() with the prefetches off, then on (set(Prefetch)), each timed; the
/// engine is left with them off.
template <class Set, class Run>
PrefetchComparison compare_prefetch(Set&& set, Run&& run) {
  std::vector<double> ratios;
  for (int pair = 0; pair < 20; ++pair) {
    double wall[2];
    for (int on = 0; on < 2; ++on) {
      set(on ? core::Prefetch::always : core::Prefetch::never);
      const auto t0 = std::chrono::steady_clock::now();
      run();
      wall[on] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    ratios.push_back(wall[0] / wall[1]);
  }
  set(core::Prefetch::never);
  std::sort(ratios.begin(), ratios.end());
  return {0.5 * (ratios[9] + ratios[10]), ratios[5], ratios[14]};
}

/// " speed_on_over_off=M lower_quartile=Q1 upper_quartile=Q3"
inline std::string describe(const PrefetchComparison& c) {
  return " speed_on_over_off=" + std::to_string(c.median) + " lower_quartile=" + std::to_string(c.lower_quartile) +
         " upper_quartile=" + std::to_string(c.upper_quartile);
}

/// --prefetch auto|always|never into `target`; anything else is refused with the allowed values.
inline void add_prefetch_option(CLI::App* cmd, core::Prefetch& target, const std::string& what) {
  cmd->add_option_function<std::string>(
      "--prefetch",
      [&target](const std::string& v) {
        const std::map<std::string, core::Prefetch> kinds{
            {"auto", core::Prefetch::automatic}, {"always", core::Prefetch::always}, {"never", core::Prefetch::never}};
        const auto k = kinds.find(v);
        if (k == kinds.end()) throw CLI::ValidationError("--prefetch", "'" + v + "'; allowed auto, always, never");
        target = k->second;
      },
      "software prefetches: auto (" + what + "), always, never");
}

}  // namespace granrheo::apps
