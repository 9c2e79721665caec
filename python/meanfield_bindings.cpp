// granrheo.meanfield.Model: the mean-field model as `granrheo meanfield` builds it (the same
// options, apps/meanfield/model_setup.hpp), its functions vectorised over numpy arrays.
#include <pybind11/stl.h>

#include <optional>

#include "apps/meanfield/model_setup.hpp"
#include "python/bindings.hpp"

namespace granrheo::python {

namespace {

namespace mf = granrheo::meanfield;

struct PyModel {
  apps::ModelOptions options;
  apps::ModelInputs inputs;
  mf::MeanFieldModel model;

  explicit PyModel(apps::ModelOptions o)
      : options(std::move(o)), inputs(apps::load_inputs(options)), model(apps::make_model(options, inputs)) {}
};

PyModel make(double mu1, double mu2, double critical_force, double transition_width, std::optional<std::string> table,
             std::optional<double> mean_force_constant, std::optional<double> mean_force_inertial, std::string rheology,
             std::optional<std::string> forces, std::string forces_use) {
  apps::ModelOptions o;
  o.mu1 = mu1, o.mu2 = mu2, o.critical_force = critical_force, o.transition_width = transition_width;
  if (table) o.friction_table = *table;
  if (mean_force_constant) o.mean_force_constant = *mean_force_constant, o.mean_force_given = "mean_force_constant";
  if (mean_force_inertial) o.mean_force_inertial = *mean_force_inertial, o.mean_force_given = "mean_force_inertial";
  o.rheology = std::move(rheology);
  if (forces) o.forces = *forces;
  o.forces_use = std::move(forces_use);
  return PyModel(std::move(o));
}

/// f(a, b) over numpy arrays broadcast against each other (a float for two scalars).
template <class F>
py::object vectorised(const F& f, const py::object& a, const py::object& b) {
  return py::vectorize([&f](double x, double y) { return f(x, y); })(a, b);
}

apps::SoftOptions soft_of(double force_over_modulus, double a, double b) { return {force_over_modulus, a, b}; }

py::dict flow_point_columns(const std::vector<mf::FlowPoint>& pts) {
  std::vector<double> gamma, p, tau, i, x, mu_eff, slope;
  std::vector<int> branch;
  std::vector<bool> stable, fold;
  for (const auto& q : pts) {
    gamma.push_back(q.shear_rate), p.push_back(q.pressure), tau.push_back(q.shear_stress), i.push_back(q.inertial_number);
    x.push_back(q.force_ratio), mu_eff.push_back(q.effective_friction), slope.push_back(q.log_rate_slope);
    branch.push_back(q.branch), stable.push_back(q.stable), fold.push_back(q.fold);
  }
  py::dict d;
  d["shear_rate"] = to_array(gamma), d["pressure"] = to_array(p), d["shear_stress"] = to_array(tau);
  d["inertial_number"] = to_array(i), d["force_ratio"] = to_array(x), d["effective_friction"] = to_array(mu_eff);
  d["log_rate_slope"] = to_array(slope), d["branch"] = to_array(branch);
  d["stable"] = py::array(py::cast(stable)).attr("astype")("bool");
  d["fold"] = py::array(py::cast(fold)).attr("astype")("bool");
  return d;
}

py::dict flow_curve(const PyModel& m, double phi, double soft, double soft_a, double soft_b, double gamma_min,
                    double gamma_max, int points) {
  const auto v = apps::make_volume_model(m.model, phi, soft_of(soft, soft_a, soft_b));
  const auto curve = mf::trace_flow_curve(*v, {.shear_rate_min = gamma_min, .shear_rate_max = gamma_max, .points = points});
  py::dict d = flow_point_columns(curve.points);
  d["volume_fraction"] = curve.volume_fraction;
  d["branches"] = curve.branches;
  d["folds"] = flow_point_columns(curve.folds);
  d["jamming_pressure"] = curve.jamming_pressure ? py::object(py::float_(*curve.jamming_pressure)) : py::none();
  d["note"] = curve.note;
  py::object jump = py::none();
  if (!curve.points.empty())
    if (const auto j = mf::shear_thickening_jump(*v, curve)) {
      py::dict k;
      k["shear_rate_up"] = j->shear_rate_up, k["pressure_before"] = j->pressure_before;
      k["pressure_after"] = py::cast(j->pressure_after), k["shear_rate_down"] = py::cast(j->shear_rate_down);
      k["pressure_down_before"] = py::cast(j->pressure_down_before);
      k["pressure_down_after"] = py::cast(j->pressure_down_after);
      jump = std::move(k);
    }
  d["jump"] = jump;
  return d;
}

py::dict onset(const PyModel& m, double soft, double soft_a, double soft_b, std::optional<double> phi_min,
               std::optional<double> phi_max) {
  mf::OnsetSearch search;
  search.phi_low = phi_min, search.phi_high = phi_max;
  const auto [o, errors] = apps::onset_with_errors(m.options, m.inputs, soft_of(soft, soft_a, soft_b), search);
  py::dict d;
  d["phi_dst"] = o.volume_fraction, d["phi_dst_error"] = errors.errors[0];
  d["gamma_c"] = o.state.shear_rate, d["gamma_c_error"] = errors.errors[1];
  d["pressure"] = o.state.pressure, d["inertial_number"] = o.state.inertial_number;
  d["force_ratio"] = o.state.force_ratio, d["effective_friction"] = o.state.effective_friction;
  d["rheology"] = m.inputs.rheology.name.empty() ? m.options.rheology : m.inputs.rheology.name;
  d["error_blocks"] = errors.blocks;
  return d;
}

py::dict pressure_imposed(const PyModel& m, const py::object& inertial_number, const py::object& force_ratio) {
  const py::module_ np = py::module_::import("numpy");
  const py::tuple both = np.attr("broadcast_arrays")(np.attr("asarray")(inertial_number, "float64"),
                                                     np.attr("asarray")(force_ratio, "float64"));
  const auto shape = both[0].attr("shape");
  const auto i = np.attr("ascontiguousarray")(both[0]).attr("ravel")().cast<py::array_t<double>>();
  const auto x = np.attr("ascontiguousarray")(both[1]).attr("ravel")().cast<py::array_t<double>>();
  const py::ssize_t n = i.size();
  py::array_t<double> mu_eff(n), mu(n), phi(n);
  for (py::ssize_t k = 0; k < n; ++k) {
    const auto s = m.model.state(i.at(k), x.at(k));
    mu_eff.mutable_at(k) = s.effective_friction, mu.mutable_at(k) = s.friction, phi.mutable_at(k) = s.volume_fraction;
  }
  py::dict d;
  d["inertial_number"] = both[0], d["force_ratio"] = both[1];
  d["effective_friction"] = mu_eff.attr("reshape")(shape);
  d["friction"] = mu.attr("reshape")(shape);
  d["volume_fraction"] = phi.attr("reshape")(shape);
  return d;
}

}  // namespace

void bind_meanfield(py::module_& m) {
  py::class_<PyModel>(m, "Model",
                      "The mean-field model (seed paper Sec. V) as `granrheo meanfield` builds it: Coulombian laws (Eqs. "
                      "4-5; 'paper' or a rheology file), the friction law (Eq. 1 tanh with S* > 0, its sharp step for "
                      "S* = 0, or a table), and the force statistics (Eqs. 7-8, or a force statistics file).")
      .def(py::init(&make), py::kw_only(), py::arg("mu1") = 0.2, py::arg("mu2") = 0.7, py::arg("critical_force") = 1.0,
           py::arg("transition_width") = 0.0, py::arg("friction_table") = py::none(),
           py::arg("mean_force_constant") = py::none(), py::arg("mean_force_inertial") = py::none(),
           py::arg("rheology") = "paper", py::arg("forces") = py::none(), py::arg("forces_use") = "both",
           "mu1, mu2 [-]; critical_force F* [N] (also the force unit of F*/(P d^2) and Gamma); transition_width S* "
           "[N]; friction_table: a file of rows 'Fn [N], mu_p'; mean_force_constant, mean_force_inertial: Eq. (8) "
           "(default 1.2 and 23); rheology: 'paper' or a rheology file; forces: a force statistics file; forces_use: "
           "mean_force, shape or both.")
      .def("effective_friction",
           [](const PyModel& p, const py::object& i, const py::object& x) {
             return vectorised([&](double a, double b) { return p.model.effective_friction(a, b); }, i, x);
           },
           py::arg("inertial_number"), py::arg("force_ratio"), "[-] mu~_p(I, F*/(P d^2)), Eqs. (6)-(8)")
      .def("friction",
           [](const PyModel& p, const py::object& i, const py::object& x) {
             return vectorised([&](double a, double b) { return p.model.friction(a, b); }, i, x);
           },
           py::arg("inertial_number"), py::arg("force_ratio"), "[-] mu = tau/P, Eq. (2)")
      .def("volume_fraction",
           [](const PyModel& p, const py::object& i, const py::object& x) {
             return vectorised([&](double a, double b) { return p.model.volume_fraction(a, b); }, i, x);
           },
           py::arg("inertial_number"), py::arg("force_ratio"), "[-] phi, Eq. (3)")
      .def("pressure_imposed", &pressure_imposed, py::arg("inertial_number"), py::arg("force_ratio"),
           "Eqs. (2)-(3) at once: a dict of arrays inertial_number, force_ratio, effective_friction, friction, "
           "volume_fraction (broadcast shapes)")
      .def("coulombian_friction",
           [](const PyModel& p, const py::object& i, const py::object& mu_p) {
             const auto laws = p.inputs.rheology.rheology();
             return vectorised([&](double a, double b) { return laws.friction(a, b); }, i, mu_p);
           },
           py::arg("inertial_number"), py::arg("mu_p"), "[-] Eq. (4) of grains with constant mu_p")
      .def("coulombian_volume_fraction",
           [](const PyModel& p, const py::object& i, const py::object& mu_p) {
             const auto laws = p.inputs.rheology.rheology();
             return vectorised([&](double a, double b) { return laws.volume_fraction(a, b); }, i, mu_p);
           },
           py::arg("inertial_number"), py::arg("mu_p"), "[-] Eq. (5) of grains with constant mu_p")
      .def("flow_curve", &flow_curve, py::arg("volume_fraction"), py::kw_only(), py::arg("soft") = 0.0,
           py::arg("soft_a") = 0.025, py::arg("soft_b") = 0.029, py::arg("gamma_min") = 1e-3, py::arg("gamma_max") = 10.0,
           py::arg("points") = 200,
           "Every branch of the volume-imposed flow curve at phi: arrays shear_rate Gamma = gammadot d^2/sqrt(F*/rho_p), "
           "pressure and shear_stress in units of rho_p d^2 gammadot^2, inertial_number, force_ratio, "
           "effective_friction, log_rate_slope, branch, stable, fold; folds, jamming_pressure (P d^2/F*), jump (the "
           "rate-imposed up/down sweeps), note. soft = F*/(E d^2) > 0: soft grains, Eq. (9); 0: rigid.")
      .def("onset", &onset, py::kw_only(), py::arg("soft") = 0.0, py::arg("soft_a") = 0.025, py::arg("soft_b") = 0.029,
           py::arg("phi_min") = py::none(), py::arg("phi_max") = py::none(),
           "phi_DST and Gamma_c with errors from the fits' covariance (0 for the paper's), as `granrheo meanfield "
           "onset` prints them: phi_dst, phi_dst_error, gamma_c, gamma_c_error, pressure, inertial_number, force_ratio, "
           "effective_friction, rheology, error_blocks.")
      .def_property_readonly("description", [](const PyModel& p) { return apps::describe(p.options, p.inputs); })
      .def("__repr__", [](const PyModel& p) { return "<granrheo.meanfield.Model: " + apps::describe(p.options, p.inputs) + ">"; });
}

}  // namespace granrheo::python
