#include "core/packing.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

#include "core/errors.hpp"
#include "core/overlap_relaxation.hpp"

namespace granrheo::core {

namespace {

double sphere_volume(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }

}  // namespace

void add_random_packing(Particles& p, const Box& box, const PackingOptions& opt) {
  require(opt.count > 0, "packing.count", opt.count, "> 0 grains");
  require(opt.diameter > 0.0, "diameter", opt.diameter, "> 0 m");
  require(opt.polydispersity >= 0.0 && opt.polydispersity < 1.0, "polydispersity",
          opt.polydispersity, "in [0, 1)");
  require(opt.density > 0.0, "density", opt.density, "> 0 kg/m^3");
  std::mt19937_64 rng(opt.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);

  const std::size_t first = p.size();
  p.reserve(first + opt.count);
  double solid = 0.0;
  for (std::size_t k = 0; k < opt.count; ++k) {
    const double d = opt.diameter * (1.0 + opt.polydispersity * (2.0 * unit(rng) - 1.0));
    Vec3 x;
    for (int a = 0; a < 3; ++a) x[a] = box.lo()[a] + unit(rng) * box.length(a);
    box.clamp_to_faces(x, 0.5 * d);
    p.add(x, 0.5 * d, opt.density);
    solid += sphere_volume(0.5 * d);
  }
  const double phi = solid / box.volume();
  require(phi < 0.63, "packing volume fraction", phi,
          "< 0.63 (random close packing of monodisperse spheres is 0.64)");

  // Grow from a volume fraction of 0.2 (or the target) to full size in stages. Measured on
  // 1e5 grains (2026-12-17): 40 stages take 10 s at phi 0.6 and 15 s at 0.62; 20 take 7.8 and
  // 13 s; 10 take 4.6 s at 0.6 but more than a minute at 0.62 (each stage's overlaps are then
  // too deep for the over-relaxed pushes), 5 more than 30 s at 0.6. Fewer stages give other
  // realizations of every seeded packing (the tests' and presets' included).
  const double tol = opt.overlap_tolerance * opt.diameter;
  const double s0 = std::min(1.0, std::cbrt(0.2 / phi));
  const int stages = s0 < 1.0 ? 40 : 1;
  OverlapRelaxation relaxation(p, box, first, 0.2 * opt.diameter);
  double worst = 0.0;
  for (int stage = 1; stage <= stages; ++stage) {
    const double s = s0 + (1.0 - s0) * stage / stages;
    const bool last = stage == stages;
    worst = relaxation.relax(s, last ? tol : 0.01 * opt.diameter, last ? 20000 : 500).worst_overlap;
  }
  relaxation.store(p);
  for (std::size_t i = first; i < p.size(); ++i) p.image[i] = {0, 0, 0};  // a fresh start
  if (worst > tol) {
    std::ostringstream msg;
    msg << "random packing at volume fraction " << phi << " did not relax: largest overlap "
        << worst / opt.diameter << " d after 20000 sweeps (tolerance " << opt.overlap_tolerance
        << " d); lower the volume fraction";
    throw SimulationError(msg.str());
  }
}

double volume_fraction(const Particles& p, const Box& box) {
  double solid = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!p.frozen[i]) solid += sphere_volume(p.radius[i]);
  return solid / box.volume();
}

}  // namespace granrheo::core
