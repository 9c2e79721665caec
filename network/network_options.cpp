#include "network/network_options.hpp"

#include <cmath>

#include "core/errors.hpp"

namespace granrheo::network {
namespace {

void require_optional(const std::optional<double>& value, const char* key, bool strictly_positive,
                      const char* allowed) {
  if (!value) return;
  const double v = *value;
  require(std::isfinite(v) && (strictly_positive ? v > 0.0 : v >= 0.0), key, v, allowed);
}

}  // namespace

void require_valid(const NetworkOptions& o) {
  require(o.sample == ContactSample::touching_free || o.sample == ContactSample::free_free ||
              o.sample == ContactSample::all,
          "network.sample", static_cast<int>(o.sample), "touching_free, free_free or all");
  require(o.linear_bins >= 1, "network.linear_bins", o.linear_bins, ">= 1");
  require(o.logarithmic_bins >= 1, "network.logarithmic_bins", o.logarithmic_bins, ">= 1");
  require(std::isfinite(o.tail_start_ratio) && o.tail_start_ratio >= 0.0,
          "network.tail_start_ratio", o.tail_start_ratio, ">= 0 (times <Fn>)");
  require_optional(o.pressure, "network.pressure", true, "> 0 Pa");
  require_optional(o.diameter, "network.diameter", true, "> 0 m");
  require_optional(o.critical_force, "network.critical_force", false, ">= 0 N");
  require_optional(o.mu_low, "network.mu_low", false, ">= 0");
  require_optional(o.mu_high, "network.mu_high", false, ">= 0");
  require(o.mu_low.has_value() == o.mu_high.has_value(),
          o.mu_low ? "network.mu_high" : "network.mu_low", "missing",
          "both mu_low and mu_high, or neither");
  require(o.rattler_threshold >= 0, "network.rattler_threshold", o.rattler_threshold,
          ">= 0 contacts");
}

}  // namespace granrheo::network
