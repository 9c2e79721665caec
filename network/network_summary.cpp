#include "network/network_summary.hpp"

#include <cmath>
#include <string>

#include "core/errors.hpp"
#include "network/contact_sample.hpp"

namespace granrheo::network {
namespace {

double mean_free_diameter(const ContactGraph& graph) {
  double sum = 0.0;
  std::size_t n = 0;
  for (GrainVertex v = 0; v < boost::num_vertices(graph); ++v)
    if (graph[v].is_free()) {
      sum += 2.0 * graph[v].radius;
      ++n;
    }
  return n > 0 ? sum / static_cast<double>(n) : 0.0;
}

bool has_free_grain(const ContactGraph& graph) {
  for (GrainVertex v = 0; v < boost::num_vertices(graph); ++v)
    if (graph[v].is_free()) return true;
  return false;
}

std::vector<ContactEdge> require_sample(const ContactGraph& graph, const NetworkOptions& o,
                                        std::size_t k) {
  if (!has_free_grain(graph))
    throw InputError("snapshot " + std::to_string(k) +
                     " has no free grains (body 0): the network observables are over free grains");
  std::vector<ContactEdge> contacts = sampled_contacts(graph, o.sample);
  if (contacts.empty())
    throw InputError("snapshot " + std::to_string(k) + " has no contacts in the sample (network.sample = " +
                     std::string(name_of(o.sample)) +
                     (o.keep_non_compressive ? ")" : ", Fn > 0 only)") +
                     ": allowed a snapshot with at least one such contact");
  return contacts;
}

SnapshotNetwork analyse_one(const rheometer::Snapshot& snapshot, const NetworkOptions& o,
                            std::size_t k, std::vector<double>* pooled_forces) {
  require_valid(o);
  const ContactGraph graph = build_contact_graph(snapshot, {o.keep_non_compressive}, k);
  const std::vector<ContactEdge> contacts = require_sample(graph, o, k);
  const std::vector<double> forces = normal_forces_of(graph, contacts);

  SnapshotNetwork s;
  s.snapshot_index = k;
  s.time = snapshot.time;
  s.strain = snapshot.strain;
  s.graph_contacts = boost::num_edges(graph);
  s.diameter = o.diameter ? *o.diameter : mean_free_diameter(graph);
  s.forces = force_statistics(forces, o.tail_start_ratio, o.critical_force);
  if (o.pressure && s.diameter > 0.0) {
    s.mean_normal_force_ratio = force_ratio(s.forces.mean_normal_force, *o.pressure, s.diameter);
    s.tail_decay_force_ratio = force_ratio(s.forces.tail.decay_force, *o.pressure, s.diameter);
  }
  std::optional<double> high_friction;
  if (o.mu_low && o.mu_high) high_friction = 0.5 * (*o.mu_low + *o.mu_high);
  s.friction = friction_statistics(graph, contacts, high_friction);
  s.coordination = coordination_of(graph, o.rattler_threshold);
  s.strong = strong_network_of(graph, s.forces.mean_normal_force);
  s.fabric = fabric_of(graph, contacts);
  if (pooled_forces) pooled_forces->insert(pooled_forces->end(), forces.begin(), forces.end());
  return s;
}

/// Mean over the snapshots where the value is finite; error across them for K >= 2, the
/// snapshot's own error for K = 1.
template <class Value, class Error>
NetworkValue average(const std::vector<SnapshotNetwork>& all, Value value, Error own_error) {
  NetworkValue out;
  double sum = 0.0;
  std::vector<double> values;
  double single_error = std::numeric_limits<double>::quiet_NaN();
  for (const SnapshotNetwork& s : all) {
    const double v = value(s);
    if (!std::isfinite(v)) continue;
    values.push_back(v);
    sum += v;
    single_error = own_error(s);
  }
  out.snapshots = values.size();
  if (values.empty()) return out;
  const double k = static_cast<double>(values.size());
  out.mean = sum / k;
  if (values.size() == 1) {
    out.error = single_error;
  } else {
    double squares = 0.0;
    for (const double v : values) squares += (v - out.mean) * (v - out.mean);
    out.error = std::sqrt(squares / (k - 1.0) / k);
  }
  return out;
}

template <class Value>
NetworkValue average(const std::vector<SnapshotNetwork>& all, Value value) {
  return average(all, value, [](const SnapshotNetwork&) { return std::numeric_limits<double>::quiet_NaN(); });
}

}  // namespace

SnapshotNetwork analyse_snapshot(const rheometer::Snapshot& snapshot, const NetworkOptions& options,
                                 std::size_t snapshot_index) {
  return analyse_one(snapshot, options, snapshot_index, nullptr);
}

std::vector<double> sampled_normal_forces(const rheometer::Snapshot& snapshot,
                                          const NetworkOptions& options, std::size_t k) {
  require_valid(options);
  const ContactGraph graph = build_contact_graph(snapshot, {options.keep_non_compressive}, k);
  return normal_forces_of(graph, require_sample(graph, options, k));
}

NetworkSummary analyse_snapshots(const std::vector<const rheometer::Snapshot*>& snapshots,
                                 const NetworkOptions& options,
                                 std::span<const std::size_t> indices) {
  require(!snapshots.empty(), "network snapshots", 0, "at least one snapshot");
  require(indices.empty() || indices.size() == snapshots.size(), "network snapshot indices",
          indices.size(), "none or one per snapshot (" + std::to_string(snapshots.size()) + ")");
  require_valid(options);
  NetworkSummary r;
  r.snapshots = snapshots.size();
  r.sample = options.sample;
  r.rattler_threshold = options.rattler_threshold;
  std::vector<double> pooled;
  for (std::size_t n = 0; n < snapshots.size(); ++n) {
    const std::size_t k = indices.empty() ? n : indices[n];
    if (snapshots[n] == nullptr)
      throw InputError("snapshot " + std::to_string(k) + " is missing (null): allowed a snapshot");
    r.per_snapshot.push_back(analyse_one(*snapshots[n], options, k, &pooled));
  }
  r.contacts = pooled.size();
  const auto& all = r.per_snapshot;
  using S = const SnapshotNetwork&;

  r.mean_normal_force = average(all, [](S s) { return s.forces.mean_normal_force; },
                                [](S s) { return s.forces.mean_normal_force_error; });
  r.mean_normal_force_ratio = average(all, [](S s) { return s.mean_normal_force_ratio; },
                                      [](S s) {
                                        return s.mean_normal_force_ratio * s.forces.mean_normal_force_error /
                                               s.forces.mean_normal_force;
                                      });
  r.tail_decay_force = average(all, [](S s) { return s.forces.tail.decay_force; },
                               [](S s) { return s.forces.tail.decay_force_error; });
  r.tail_decay_force_ratio = average(all, [](S s) { return s.tail_decay_force_ratio; }, [](S s) {
    return s.tail_decay_force_ratio * s.forces.tail.decay_force_error / s.forces.tail.decay_force;
  });
  r.fraction_above_critical = average(all, [](S s) { return s.forces.fraction_above_critical; },
                                      [](S s) { return s.forces.fraction_above_critical_error; });
  r.fraction_high_friction = average(all, [](S s) { return s.friction.fraction_high_friction; },
                                     [](S s) { return s.friction.fraction_high_friction_error; });
  r.fraction_sliding = average(all, [](S s) { return s.friction.fraction_sliding; },
                               [](S s) { return s.friction.fraction_sliding_error; });
  r.effective_friction = average(all, [](S s) { return s.friction.effective_friction; },
                                 [](S s) { return s.friction.effective_friction_error; });
  r.coordination = average(all, [](S s) { return s.coordination.coordination; });
  r.coordination_without_rattlers =
      average(all, [](S s) { return s.coordination.coordination_without_rattlers; });
  r.rattler_fraction = average(all, [](S s) {
    return static_cast<double>(s.coordination.rattlers) / static_cast<double>(s.coordination.free_grains);
  });
  r.strong_contact_fraction = average(all, [](S s) {
    return s.strong.candidates > 0
               ? static_cast<double>(s.strong.contacts) / static_cast<double>(s.strong.candidates)
               : std::numeric_limits<double>::quiet_NaN();
  });
  r.strong_components = average(all, [](S s) { return static_cast<double>(s.strong.components); });
  r.largest_strong_component =
      average(all, [](S s) { return static_cast<double>(s.strong.largest_component); });
  r.percolating_fraction = average(all, [](S s) { return s.strong.percolates ? 1.0 : 0.0; });
  r.fabric_anisotropy = average(all, [](S s) { return s.fabric.anisotropy; });
  r.fabric_angle_xz = average(all, [](S s) { return s.fabric.angle_xz; });
  for (int a = 0; a < 3; ++a)
    r.fabric_eigenvalues[a] = average(all, [a](S s) { return s.fabric.eigenvalues[a]; });
  for (const SnapshotNetwork& s : all)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        r.fabric_tensor[a][b] += s.fabric.tensor[a][b] / static_cast<double>(all.size());

  r.linear_histogram = linear_force_histogram(pooled, options.linear_bins);
  bool any_positive = false;
  double sum = 0.0;
  for (const double f : pooled) {
    any_positive = any_positive || f > 0.0;
    sum += f;
  }
  if (any_positive)
    r.logarithmic_histogram = logarithmic_force_histogram(pooled, options.logarithmic_bins);
  const double pooled_mean = sum / static_cast<double>(pooled.size());
  r.pooled_tail = fit_exponential_tail(pooled, options.tail_start_ratio * pooled_mean);
  r.pooled_normal_forces = std::move(pooled);
  if (r.pooled_tail.decay_force > 0.0) {
    r.rescaled_linear_histogram = rescaled(r.linear_histogram, r.pooled_tail.decay_force);
    if (any_positive)
      r.rescaled_logarithmic_histogram = rescaled(r.logarithmic_histogram, r.pooled_tail.decay_force);
  }
  return r;
}

}  // namespace granrheo::network
