// The Verlet skin changes the cost, never the answer: the neighbour lists hold every pair
// within the contact distance for any skin, so only the order of the force sums (round-off,
// then chaos) differs, and mu agrees within its statistical error.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "rheometer/scene.hpp"
#include "rheometer/shear_run.hpp"

using namespace granrheo::rheometer;

TEST_CASE("The skin knob leaves mu and phi unchanged within their statistical errors", "[accuracy][skin]") {
  auto run = [](double skin) {
    const Scene s = parse_scene("preset = \"quick\"\n", "skin test",
                                {"run.strain=22", "run.transient_strain=2", "run.progress_seconds=0",
                                 "time.skin_d=" + std::to_string(skin), "threads=2"});
    return run_shear_cell(s);
  };
  // The quick cell over 20 strain units (shorter averages underestimate their errors).
  const RunOutcome thin = run(0.05), thick = run(0.4);
  for (const char* name : {"mu", "volume_fraction", "pressure_rescaled"}) {
    const auto& a = thin.result(name);
    const auto& b = thick.result(name);
    const double sigma = std::hypot(a.error, b.error);
    INFO(name << ": skin 0.05 d " << a.mean << " +- " << a.error << ", skin 0.4 d " << b.mean << " +- " << b.error);
    // mu within 3 sigma (a false alarm in 0.3% of realizations; a run is deterministic for a
    // build and thread count). phi and P/(rho d^2 gdot^2) within 4: block averages over 20
    // strain units underestimate their errors by up to 1.5x (docs/accuracy.md, the strain knob).
    CHECK(std::abs(a.mean - b.mean) < (std::string(name) == "mu" ? 3.0 : 4.0) * sigma);
  }
  // ... and the thick skin rebuilds the lists less often.
  CHECK(thick.cost.list_builds < thin.cost.list_builds);
}
