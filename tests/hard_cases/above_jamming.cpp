// SPEC §8, volume imposed above jamming (phi > phi_c(mu_2) ~ 0.588): rigid grains cannot
// flow there, so the pressure diverges as E -> infinity and soft grains overlap until the
// engine's overlap limit. The run must then stop with a message naming the contact, its
// overlap, P/E and phi_c, never go on with garbage; just below jamming it must flow.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>

#include "hard_cases/hard_case_support.hpp"
#include "meanfield/coulombian_rheology.hpp"
#include "rheometer/shear_run.hpp"

using namespace granrheo;

namespace {

rheometer::Scene volume_scene(double phi) {
  return testing::quick_scene("[friction]\nlaw = \"coulomb\"\nmu = 0.7\n[drive]\nmode = \"volume\"\n"
                              "volume_fraction = " + std::to_string(phi) + "\nshear_rate = 20.0\n"
                              "[run]\nstrain = 2.0\nsample_strain = 0.01\nprogress_seconds = 0.0\n");
}

// The number that follows `key` (and " =", if there) in `text`; NaN if none.
double number_after(const std::string& text, const std::string& key) {
  std::size_t at = text.find(key);
  if (at == std::string::npos) return std::nan("");
  at += key.size();
  if (text.compare(at, 2, " =") == 0) at += 2;
  const char* start = text.c_str() + at;
  char* end = nullptr;
  const double v = std::strtod(start, &end);
  return end == start ? std::nan("") : v;
}

}  // namespace

TEST_CASE("Above jamming: phi = 0.60 > phi_c(0.7) stops naming the contact, its overlap and phi_c",
          "[hard_cases][jamming]") {
  // The jamming estimate the apps pass in: the paper's phi_c(mu_p) (the rheometer has none).
  const rheometer::RunHooks hooks{.progress = {}, .jamming_fraction = meanfield::paper_jamming_fraction};
  const std::string what = testing::diagnostic_of([&] { rheometer::run_shear_cell(volume_scene(0.60), {}, false, hooks); });
  INFO(what);
  CHECK_THAT(what, Catch::Contains("overlap limit exceeded") && Catch::Contains("contact between grains") &&
                       Catch::Contains("above jamming") && Catch::Contains("lower drive.volume_fraction"));
  const double overlap = number_after(what, "has overlap");  // of the smaller diameter
  CHECK(overlap == Approx(0.1).epsilon(0.05));               // stopped at the limit, not far past it
  const double pe = number_after(what, "P/E"), phi_c = number_after(what, "phi_c");
  CHECK(std::isfinite(pe));
  CHECK(pe > 1e-4);  // elastic: the pressure set by E
  CHECK(pe < 1e-2);
  CHECK(phi_c == Approx(0.5877).epsilon(1e-3));  // the paper's fit for mu_p = 0.7 (SPEC §6)
}

TEST_CASE("Just below jamming: phi = 0.585 flows with a finite pressure", "[hard_cases][jamming]") {
  const rheometer::RunOutcome r = rheometer::run_shear_cell(volume_scene(0.585));
  const double p = r.result("pressure").mean;
  INFO("P = " << p << " Pa, mu = " << r.result("mu").mean << ", max overlap " << testing::largest_overlap(r));
  CHECK(std::isfinite(p));
  CHECK(p > 0.0);
  CHECK(p < 1e7 * 1e-2);  // P/E < 1e-2
  CHECK(std::isfinite(r.result("mu").mean));
  CHECK(testing::largest_overlap(r) < 0.1);
}
