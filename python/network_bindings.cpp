// granrheo.network.analyse's compiled part: the analysis `granrheo network` makes of one run
// file (apps/network/run_analysis.hpp), as Python values and numpy arrays.
#include <pybind11/stl.h>

#include "apps/network/run_analysis.hpp"
#include "python/bindings.hpp"

namespace granrheo::python {

namespace {

py::dict value(const network::NetworkValue& v, const std::string& unit) {
  py::dict d;
  d["mean"] = v.mean, d["error"] = v.error, d["snapshots"] = v.snapshots, d["unit"] = unit;
  return d;
}

py::dict histogram(const network::ForceHistogram& h) {
  py::dict d;
  d["edges"] = to_array(h.edges), d["centres"] = to_array(h.centres), d["counts"] = to_array(h.counts);
  d["density"] = to_array(h.density), d["density_error"] = to_array(h.density_error);
  d["samples"] = h.samples, d["outside"] = h.outside;
  return d;
}

py::dict analyse(const std::string& path, const std::string& snapshot, int rattler_threshold, const std::string& law,
                 double mu1, double mu2, double critical_force_pd2, double transition_width_ratio) {
  apps::TrialLaw t;
  t.mu1 = mu1, t.mu2 = mu2, t.critical_force_pd2 = critical_force_pd2, t.transition_width_ratio = transition_width_ratio;
  const auto trial = apps::trial_law(law, t);
  apps::NetworkRunResult r = [&] {
    py::gil_scoped_release no_gil;
    return apps::analyse_run(path, snapshot, rattler_threshold, trial);
  }();
  const auto& s = r.summary;
  py::dict values;
  for (const auto& v : apps::named_values(s)) values[py::str(v.name)] = value(v.value, v.unit);
  py::dict hist;
  hist["linear"] = histogram(s.linear_histogram), hist["logarithmic"] = histogram(s.logarithmic_histogram);
  hist["rescaled_linear"] = histogram(s.rescaled_linear_histogram);
  hist["rescaled_logarithmic"] = histogram(s.rescaled_logarithmic_histogram);
  const auto& f = r.friction;
  py::dict friction;
  friction["law"] = f.law, friction["force_dependent"] = f.force_dependent, friction["force_ratio"] = f.force_ratio;
  friction["empirical"] = f.empirical, friction["measured_forces"] = f.measured_forces;
  friction["exponential"] = f.exponential, friction["measured_shape"] = f.measured_shape;
  friction["mu_exponential"] = f.mu_exponential, friction["phi_exponential"] = f.phi_exponential;
  friction["mu_measured_shape"] = f.mu_measured_shape, friction["phi_measured_shape"] = f.phi_measured_shape;
  friction["mu_run"] = f.mu_run, friction["phi_run"] = f.phi_run;
  py::dict d;
  d["path"] = r.run.path, d["snapshots"] = s.snapshots, d["contacts"] = s.contacts;
  d["snapshot_indices"] = to_array(r.run.indices);
  d["pressure"] = r.run.pressure, d["inertial_number"] = r.run.inertial_number;
  d["inertial_number_error"] = r.run.inertial_number_error, d["diameter"] = r.run.diameter;
  d["values"] = values, d["histograms"] = hist, d["friction"] = friction;
  d["normal_forces"] = to_array(s.pooled_normal_forces);
  py::list fabric;
  for (const auto& row : s.fabric_tensor) fabric.append(py::make_tuple(row[0], row[1], row[2]));
  d["fabric_tensor"] = py::module_::import("numpy").attr("array")(fabric);
  return d;
}

}  // namespace

void bind_network(py::module_& m) {
  m.def("_analyse", &analyse, py::arg("path"), py::arg("snapshot") = "all",
        py::arg("rattler_threshold") = apps::kDefaultRattlerThreshold, py::arg("law") = "", py::arg("mu1") = 0.2,
        py::arg("mu2") = 0.7, py::arg("critical_force_pd2") = 1.0, py::arg("transition_width_ratio") = 0.1);
}

}  // namespace granrheo::python
