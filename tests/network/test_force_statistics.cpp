// Force statistics of the contact network: normalised P(Fn) histograms, the maximum-likelihood
// exponential tail, the empirical mu~_p against the mean-field quadrature (Eqs. 6-7), fractions,
// and the average over snapshots.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "contact/friction_laws.hpp"
#include "meanfield/effective_friction.hpp"
#include "network/exponential_tail.hpp"
#include "network/force_histogram.hpp"
#include "network/force_statistics.hpp"
#include "network/network_summary.hpp"
#include "network/snapshot_builder.hpp"

using namespace granrheo;
using namespace granrheo::network;
using granrheo::testing::periodic_cubic_lattice;
using granrheo::testing::SnapshotBuilder;

namespace {

std::vector<double> exponential_forces(double mean, std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::exponential_distribution<double> draw(1.0 / mean);
  std::vector<double> f(n);
  for (double& x : f) x = draw(rng);
  return f;
}

double integral(const ForceHistogram& h) {
  double sum = 0.0;
  for (std::size_t k = 0; k < h.density.size(); ++k) sum += h.density[k] * (h.edges[k + 1] - h.edges[k]);
  return sum;
}

/// A snapshot whose contacts carry the given forces (random pairs among 200 free grains,
/// random directions) and mu_p of the law at each force.
template <class Law>
SnapshotBuilder snapshot_with_forces(const std::vector<double>& forces, const Law& law, unsigned seed) {
  SnapshotBuilder b;
  const double d = SnapshotBuilder::diameter;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 200; ++k) b.grain(10 * d * u(rng), 10 * d * u(rng), 10 * d * u(rng));
  std::uniform_int_distribution<std::uint32_t> pick(1000, 1199);
  std::normal_distribution<double> gauss;
  for (const double f : forces) {
    const std::uint32_t i = pick(rng);
    std::uint32_t j = pick(rng);
    while (j == i) j = pick(rng);
    const double x = gauss(rng), y = gauss(rng), z = gauss(rng), r = std::sqrt(x * x + y * y + z * z);
    const double mu = law.mu(f);
    b.contact(i, j, f, {d * x / r, d * y / r, d * z / r}, mu, f > 0 && u(rng) < 0.25);
  }
  return b;
}

}  // namespace

TEST_CASE("P(Fn) histograms are probability densities with counting errors", "[network][forces][histogram]") {
  std::vector<double> forces = exponential_forces(2.0, 20000, 7);
  const ForceHistogram lin = linear_force_histogram(forces, 40);
  CHECK(lin.edges.size() == 41);
  CHECK(lin.edges.front() == 0.0);
  CHECK(lin.samples == forces.size());
  CHECK(lin.outside == 0);
  CHECK(integral(lin) == Approx(1.0).epsilon(1e-12));
  std::size_t total = 0;
  for (std::size_t c : lin.counts) total += c;
  CHECK(total == forces.size());
  const double w = lin.edges[1] - lin.edges[0];
  CHECK(lin.density_error[3] == Approx(std::sqrt(double(lin.counts[3])) / (forces.size() * w)));
  CHECK(lin.centres[0] == Approx(0.5 * w));
  // The density follows exp(-F/2)/2 in the first bins (within 5 counting errors).
  for (std::size_t k = 0; k < 5; ++k) {
    const double exact = (std::exp(-lin.edges[k] / 2) - std::exp(-lin.edges[k + 1] / 2)) / w;
    CHECK(std::abs(lin.density[k] - exact) < 5 * lin.density_error[k]);
  }

  forces.push_back(0.0);
  forces.push_back(-1e-9);
  const ForceHistogram log = logarithmic_force_histogram(forces, 25);
  CHECK(log.samples == forces.size() - 2);  // the density of the positive forces
  CHECK(integral(log) == Approx(1.0).epsilon(1e-12));
  CHECK(log.edges.back() / log.edges[log.edges.size() - 2] == Approx(log.edges[1] / log.edges[0]));
  CHECK(log.centres[2] == Approx(std::sqrt(log.edges[2] * log.edges[3])));
  const ForceHistogram lin2 = linear_force_histogram(forces, 40);
  CHECK(lin2.edges.front() == -1e-9);
  CHECK(integral(lin2) == Approx(1.0).epsilon(1e-12));

  // Rescaled: F0 P(F) against F/F0 keeps unit mass.
  const ForceHistogram r = rescaled(lin, 2.0);
  CHECK(r.edges.back() == Approx(lin.edges.back() / 2));
  CHECK(r.density[0] == Approx(2 * lin.density[0]));
  CHECK(integral(r) == Approx(1.0).epsilon(1e-12));

  // Explicit edges: forces outside are counted in N but not in the bins.
  const ForceHistogram part = histogram_on(forces, linear_edges(0.0, 1.0, 10), false);
  CHECK(part.outside > 0);
  CHECK(integral(part) == Approx(1.0 - double(part.outside) / part.samples).epsilon(1e-12));
}

TEST_CASE("The maximum-likelihood tail recovers F0 from 1e5 exponential forces", "[network][forces][tail]") {
  const double f0 = 2.5;
  const std::vector<double> forces = exponential_forces(f0, 100000, 2024);
  const ForceStatistics s = force_statistics(forces, 1.0, 4.0);
  CHECK(s.mean_normal_force == Approx(f0).epsilon(0.02));
  CHECK(s.tail.start == s.mean_normal_force);
  CHECK(s.tail.samples == forces.size());
  // About e^-1 of the forces lie above <Fn> = F0.
  CHECK(double(s.tail.count) / forces.size() == Approx(std::exp(-1.0)).epsilon(0.02));
  CHECK(s.tail.decay_force == Approx(f0).epsilon(0.02));
  CHECK(std::abs(s.tail.decay_force - f0) < 3 * s.tail.decay_force_error);
  CHECK(s.tail.decay_force_error == Approx(s.tail.decay_force / std::sqrt(double(s.tail.count))));
  // A pure exponential has A = 1/F0 at every truncation.
  CHECK(s.tail.amplitude == Approx(1.0 / f0).epsilon(0.05));
  CHECK(s.fraction_above_critical == Approx(std::exp(-4.0 / f0)).epsilon(0.03));
  CHECK(s.fraction_above_critical_error ==
        Approx(std::sqrt(s.fraction_above_critical * (1 - s.fraction_above_critical) / forces.size())));
  // A later start gives the same F0 (memorylessness).
  CHECK(fit_exponential_tail(forces, 2 * f0).decay_force == Approx(f0).epsilon(0.03));
  CHECK(force_ratio(6.0, 2.0, 0.5) == Approx(12.0));
}

TEST_CASE("Empirical mu~_p over exponential forces matches the mean-field quadrature", "[network][forces][friction]") {
  const double f0 = 1.5;
  const std::vector<double> forces = exponential_forces(f0, 100000, 99);
  NetworkOptions options;
  options.mu_low = 0.2;
  options.mu_high = 0.7;
  options.critical_force = 2.0;

  SECTION("tanh law") {
    const contact::TanhFriction law(0.2, 0.7, 2.0, 0.3);
    const SnapshotBuilder b = snapshot_with_forces(forces, law, 5);
    const SnapshotNetwork s = analyse_snapshot(b.snapshot, options);
    const double quadrature = meanfield::EffectiveFriction(law).at_mean_force(f0);
    CHECK(s.friction.contacts == forces.size());
    CHECK(std::abs(s.friction.effective_friction - quadrature) < 3 * s.friction.effective_friction_error);
    CHECK(s.friction.effective_friction ==
          Approx(meanfield::effective_friction_of_samples(law, forces)).epsilon(1e-12));
    // mu_p > (mu1 + mu2)/2 exactly when Fn > F* for tanh: both fractions are exp(-F*/F0).
    CHECK(s.friction.fraction_high_friction == s.forces.fraction_above_critical);
    CHECK(std::abs(s.friction.fraction_high_friction - std::exp(-2.0 / f0)) <
          3 * s.friction.fraction_high_friction_error);
    CHECK(s.friction.fraction_sliding == Approx(0.25).margin(0.01));
    CHECK(s.forces.tail.decay_force == Approx(f0).epsilon(0.02));

    const NetworkSummary one = analyse_snapshots({&b.snapshot}, options);
    CHECK(one.effective_friction.mean == s.friction.effective_friction);
    CHECK(one.effective_friction.error == s.friction.effective_friction_error);
    CHECK(one.effective_friction.snapshots == 1);
    CHECK(one.tail_decay_force.error == s.forces.tail.decay_force_error);
    CHECK(std::isnan(one.coordination.error));
    CHECK(one.contacts == forces.size());
    CHECK(one.pooled_tail.decay_force == s.forces.tail.decay_force);
    // The pooled histogram feeds the mean-field average of Eq. (6): the bin masses sum to 1,
    // and with 50 bins of ~0.35 N (uniform within each bin) mu~_p agrees to ~1e-3.
    const std::vector<double> masses = bin_masses(one.linear_histogram);
    double total = 0.0;
    for (const double m : masses) total += m;
    CHECK(total == Approx(1.0).epsilon(1e-12));
    CHECK(meanfield::effective_friction_of_histogram(law, one.linear_histogram.edges, masses) ==
          Approx(quadrature).margin(5e-3));
    // F0 P(F) against F/F0 is close to exp(-x) in the first bins.
    const ForceHistogram& r = one.rescaled_linear_histogram;
    for (std::size_t k = 0; k < 3; ++k) {
      const double w = r.edges[k + 1] - r.edges[k];
      const double scale = one.pooled_tail.decay_force / f0;  // x = F/F0 measured
      const double exact = (std::exp(-r.edges[k] * scale) - std::exp(-r.edges[k + 1] * scale)) / w;
      CHECK(std::abs(r.density[k] - exact) < 5 * r.density_error[k]);
    }
  }
  SECTION("step law") {
    const contact::StepFriction law(0.2, 0.7, 2.0);
    const SnapshotBuilder b = snapshot_with_forces(forces, law, 6);
    const SnapshotNetwork s = analyse_snapshot(b.snapshot, options);
    const double closed_form = meanfield::sharp_effective_friction(0.2, 0.7, 2.0, f0);
    CHECK(meanfield::EffectiveFriction(law).at_mean_force(f0) == Approx(closed_form).epsilon(1e-14));
    CHECK(std::abs(s.friction.effective_friction - closed_form) < 3 * s.friction.effective_friction_error);
  }
}

TEST_CASE("Averages over snapshots: errors across snapshots, histograms pooled", "[network][summary]") {
  const SnapshotBuilder a = periodic_cubic_lattice(4, 1.0);
  const SnapshotBuilder b = periodic_cubic_lattice(4, 3.0);
  NetworkOptions o;
  o.pressure = 1e3;
  o.linear_bins = 10;
  const NetworkSummary s = analyse_snapshots({&a.snapshot, &b.snapshot}, o);
  CHECK(s.snapshots == 2);
  CHECK(s.contacts == 2 * 192);
  CHECK(s.mean_normal_force.mean == Approx(2.0));
  CHECK(s.mean_normal_force.error == Approx(1.0));  // s = sqrt(2), over sqrt(2)
  CHECK(s.mean_normal_force.snapshots == 2);
  const double d = SnapshotBuilder::diameter;  // the mean free-grain diameter by default
  CHECK(s.mean_normal_force_ratio.mean == Approx(2.0 / (1e3 * d * d)));
  CHECK(s.coordination.mean == 6.0);
  CHECK(s.coordination.error == 0.0);
  CHECK(s.coordination_without_rattlers.mean == 6.0);
  CHECK(s.rattler_fraction.mean == 0.0);
  CHECK(s.fabric_anisotropy.mean == Approx(0.0).margin(1e-12));
  CHECK(s.fabric_tensor[1][1] == Approx(1.0 / 3));
  // Equal forces within each snapshot: no tail there, so F0 is not measured per snapshot ...
  CHECK(!s.tail_decay_force.measured());
  CHECK(std::isnan(s.tail_decay_force.mean));
  // ... but the pooled forces (1 and 3 N, mean 2 N) have a tail F - 2 N = 1 N.
  CHECK(s.pooled_tail.count == 192);
  CHECK(s.pooled_tail.decay_force == Approx(1.0));
  CHECK(integral(s.linear_histogram) == Approx(1.0).epsilon(1e-12));
  CHECK(s.linear_histogram.counts.front() == 0);  // bins on [0, 3 N]: 1 N falls in bin 3
  CHECK(s.linear_histogram.counts[3] == 192);
  CHECK(s.linear_histogram.counts.back() == 192);
  CHECK(integral(s.logarithmic_histogram) == Approx(1.0).epsilon(1e-12));
  CHECK(!s.fraction_above_critical.measured());  // no F* given
  CHECK(!s.fraction_high_friction.measured());   // no mu1, mu2 given
  CHECK(s.fraction_sliding.mean == 0.0);
  CHECK(s.effective_friction.mean == Approx(0.5));
  CHECK(s.per_snapshot.size() == 2);
  CHECK(s.per_snapshot[1].forces.mean_normal_force == 3.0);

  // Free-free sample and keeping tensile contacts.
  SnapshotBuilder c = periodic_cubic_lattice(2, 1.0);
  const auto plate = c.grain(0, 0, -1e-3, 1);
  c.contact(1000, plate, 5.0);
  c.contact(1001, plate, -1e-9);
  NetworkOptions ff;
  ff.sample = ContactSample::free_free;
  CHECK(analyse_snapshot(c.snapshot, ff).forces.mean_normal_force == 1.0);
  CHECK(analyse_snapshot(c.snapshot, {}).forces.contacts == 25);
  NetworkOptions keep;
  keep.keep_non_compressive = true;
  const SnapshotNetwork kept = analyse_snapshot(c.snapshot, keep);
  CHECK(kept.forces.contacts == 26);
  CHECK(kept.graph_contacts == 26);
}
