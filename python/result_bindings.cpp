// granrheo.Result, granrheo.SteadyValue, granrheo.Snapshot and granrheo.read (python/result.hpp).
#include <pybind11/stl.h>

#include "python/bindings.hpp"
#include "python/result.hpp"
#include "python/scene.hpp"

namespace granrheo::python {

rheometer::Snapshot PyResult::snapshot(std::size_t k) const {
  if (k >= snapshot_count) throw py::index_error("snapshot " + std::to_string(k) + " of " + std::to_string(snapshot_count));
  if (snapshots) return (*snapshots)[k];
  return rheometer::read_run_file_snapshot(path, k);
}

PyResult result_of_run(rheometer::RunRecord r, std::string path, std::string stop_reason,
                       std::vector<std::string> warnings) {
  auto snaps = std::make_shared<std::vector<rheometer::Snapshot>>(std::move(r.snapshots));
  r.snapshots.clear();
  PyResult out;
  out.snapshot_count = snaps->size();
  out.snapshots = std::move(snaps);
  out.record = std::make_shared<const rheometer::RunRecord>(std::move(r));
  out.path = std::move(path), out.stop_reason = std::move(stop_reason), out.warnings = std::move(warnings);
  return out;
}

PyResult read_result(const std::string& path) {
  PyResult out;
  out.record = std::make_shared<const rheometer::RunRecord>(rheometer::read_run_file(path, false));
  out.snapshot_count = rheometer::run_file_snapshot_count(path);
  out.path = path;
  return out;
}

namespace {

const rheometer::SteadyValue& steady(const PyResult& r, const std::string& name) {
  for (const auto& v : r.record->results)
    if (v.name == name) return v;
  std::string known;
  for (const auto& v : r.record->results) known += (known.empty() ? "" : ", ") + v.name;
  throw py::key_error(name + " is not a steady value of this run (it has " + (known.empty() ? "none" : known) + ")");
}

py::dict contacts_of(const rheometer::Snapshot& s) {
  std::vector<std::uint32_t> i, j;
  std::vector<double> fn, ft, mu;
  std::vector<std::uint8_t> sliding;
  std::vector<std::array<double, 3>> branch, force;
  for (const auto& c : s.contacts) {
    i.push_back(c.i), j.push_back(c.j), fn.push_back(c.normal_force), ft.push_back(c.tangential_force);
    mu.push_back(c.friction_coefficient), sliding.push_back(c.sliding), branch.push_back(c.branch), force.push_back(c.force);
  }
  py::dict d;
  d["i"] = to_array(i), d["j"] = to_array(j), d["normal_force"] = to_array(fn), d["tangential_force"] = to_array(ft);
  d["friction_coefficient"] = to_array(mu), d["sliding"] = to_array(sliding);
  d["branch"] = to_rows3(branch), d["force"] = to_rows3(force);
  return d;
}

py::dict numbers(const std::map<std::string, double>& m) {
  py::dict d;
  for (const auto& [k, v] : m) d[py::str(k)] = v;
  return d;
}

}  // namespace

void bind_result(py::module_& m) {
  py::class_<rheometer::SteadyValue>(m, "SteadyValue", "A steady-state mean with its block-averaged standard error.")
      .def_readonly("name", &rheometer::SteadyValue::name)
      .def_readonly("mean", &rheometer::SteadyValue::mean, "the mean over the steady samples, in `unit`")
      .def_readonly("error", &rheometer::SteadyValue::error, "its standard error (block averaging), in `unit`")
      .def_readonly("unit", &rheometer::SteadyValue::unit)
      .def("__float__", [](const rheometer::SteadyValue& v) { return v.mean; })
      .def("__repr__", [](const rheometer::SteadyValue& v) {
        return py::str("<{} = {:.6g} +- {:.2g} {}>").format(v.name, v.mean, v.error, v.unit).cast<std::string>();
      });

  py::class_<rheometer::Snapshot>(m, "Snapshot", "The grains at one time: arrays in SI units, one row per grain.")
      .def_readonly("time", &rheometer::Snapshot::time, "[s]")
      .def_readonly("strain", &rheometer::Snapshot::strain, "[-]")
      .def_property_readonly("position", [](const rheometer::Snapshot& s) { return to_rows3(s.position); },
                             "[m] N x 3, wrapped into the box")
      .def_property_readonly("velocity", [](const rheometer::Snapshot& s) { return to_rows3(s.velocity); }, "[m/s] N x 3")
      .def_property_readonly("angular_velocity", [](const rheometer::Snapshot& s) { return to_rows3(s.angular_velocity); },
                             "[rad/s] N x 3 (the final state only; 0 x 3 otherwise)")
      .def_property_readonly("radius", [](const rheometer::Snapshot& s) { return to_array(s.radius); }, "[m] N")
      .def_property_readonly("id", [](const rheometer::Snapshot& s) { return to_array(s.id); }, "persistent grain ids, N")
      .def_property_readonly("body", [](const rheometer::Snapshot& s) { return to_array(s.body); },
                             "0 free grain, 1 bottom plate, 2 top plate; N")
      .def_property_readonly(
          "contacts", [](const rheometer::Snapshot& s) { return s.has_contacts ? py::object(contacts_of(s)) : py::none(); },
          "None, or a dict of arrays over the M contacts: i, j (grain ids; force on i from j), normal_force [N], "
          "tangential_force [N], friction_coefficient [-], sliding (0/1), branch [m] M x 3 (x_i - x_j), force [N] M x 3")
      .def("__len__", [](const rheometer::Snapshot& s) { return s.position.size(); })
      .def("__repr__", [](const rheometer::Snapshot& s) {
        return "<granrheo.Snapshot at strain " + py::str(py::float_(s.strain)).cast<std::string>() + ": " +
               std::to_string(s.position.size()) + " grains" +
               (s.has_contacts ? ", " + std::to_string(s.contacts.size()) + " contacts" : "") + ">";
      });

  py::class_<PyResult>(m, "Result",
                       "One run: a mapping of its steady values (result['mu'].mean, .error), its series and profile as "
                       "numpy arrays, its final state, scene, cost and snapshots (read only when asked).")
      .def("__getitem__", &steady, py::arg("name"), py::return_value_policy::copy)
      .def("__contains__", [](const PyResult& r, const std::string& name) {
        for (const auto& v : r.record->results)
          if (v.name == name) return true;
        return false;
      })
      .def("__len__", [](const PyResult& r) { return r.record->results.size(); })
      .def("__iter__", [](const PyResult& r) {
        py::list names;
        for (const auto& v : r.record->results) names.append(v.name);
        return names.attr("__iter__")();
      })
      .def("keys", [](const PyResult& r) {
        std::vector<std::string> names;
        for (const auto& v : r.record->results) names.push_back(v.name);
        return names;
      })
      .def("values", [](const PyResult& r) { return r.record->results; })
      .def("items", [](const PyResult& r) {
        std::vector<std::pair<std::string, rheometer::SteadyValue>> out;
        for (const auto& v : r.record->results) out.emplace_back(v.name, v);
        return out;
      })
      .def("get", [](const PyResult& r, const std::string& name, py::object fallback) {
        for (const auto& v : r.record->results)
          if (v.name == name) return py::cast(v);
        return fallback;
      }, py::arg("name"), py::arg("default") = py::none())
      .def_property_readonly("series", [](const PyResult& r) {
        py::dict d;
        const auto& s = r.record->series;
        for (std::size_t c = 0; c < s.names.size(); ++c) d[py::str(s.names[c])] = to_array(s.columns[c]);
        return d;
      }, "The time series, one numpy array per column (one row per sample); units in series_units.")
      .def_property_readonly("series_units", [](const PyResult& r) {
        py::dict d;
        const auto& s = r.record->series;
        for (std::size_t c = 0; c < s.names.size(); ++c) d[py::str(s.names[c])] = s.units[c];
        return d;
      })
      .def_property_readonly("profile", [](const PyResult& r) {
        const auto& p = r.record->profile;
        py::dict d;
        d["z"] = to_array(p.z), d["velocity_x"] = to_array(p.velocity_x), d["velocity_x_error"] = to_array(p.velocity_x_error);
        d["volume_fraction"] = to_array(p.volume_fraction), d["volume_fraction_error"] = to_array(p.volume_fraction_error);
        return d;
      }, "Steady profiles along z: z [m] above the bottom plate's inner plane, velocity_x [m/s], volume_fraction [-], "
         "with their errors.")
      .def_property_readonly("final_state", [](const PyResult& r) {
        return r.record->has_final_state ? py::cast(r.record->final_state) : py::none();
      }, "The grains at the end (angular velocities included), or None for files of older versions.")
      .def_property_readonly("final_top_plane", [](const PyResult& r) { return r.record->final_top_plane; },
                             "[m] the top plate's inner plane at the end")
      .def_property_readonly("scene", [](const PyResult& r) { return PyScene(r.record->scene_toml, r.path); },
                             "The scene of the run, as it was understood.")
      .def_property_readonly("attributes", [](const PyResult& r) {
        py::dict d = numbers(r.record->numeric_attributes);
        for (const auto& [k, v] : r.record->text_attributes) d[py::str(k)] = v;
        return d;
      }, "The file's root attributes (text and numbers; lengths in m, times in s).")
      .def_property_readonly("cost", [](const PyResult& r) {
        py::dict d;
        for (const char* k : {"wall_seconds", "cpu_seconds", "steps", "particle_steps_per_second", "collisions_per_second",
                              "contact_updates_per_second", "threads", "grains"}) {
          const auto it = r.record->numeric_attributes.find(k);
          if (it != r.record->numeric_attributes.end()) d[k] = it->second;
        }
        return d;
      }, "What the run cost: wall_seconds, cpu_seconds, steps, particle_steps_per_second (and the rigid engines' rates).")
      .def_property_readonly("status", [](const PyResult& r) {
        const auto it = r.record->text_attributes.find("status");
        return it == r.record->text_attributes.end() ? std::string("complete") : it->second;
      }, "'complete' or 'interrupted'")
      .def_readonly("path", &PyResult::path, "the run file")
      .def_readonly("stop_reason", &PyResult::stop_reason, "a run's ('strain reached', 'target error reached', "
                                                             "'interrupted'); '' for a file read")
      .def_readonly("warnings", &PyResult::warnings)
      .def_property_readonly("code_version", [](const PyResult& r) { return r.record->code_version; })
      .def_property_readonly("seed", [](const PyResult& r) { return r.record->seed; })
      .def_property_readonly("snapshot_count", [](const PyResult& r) { return r.snapshot_count; })
      .def("snapshot", &PyResult::snapshot, py::arg("k"), "Snapshot k (read from the file when the result was read).")
      .def("__repr__", [](const PyResult& r) {
        return "<granrheo.Result " + r.path + ": " + std::to_string(r.record->results.size()) + " steady values, " +
               std::to_string(r.snapshot_count) + " snapshots>";
      });

  m.def("read", &read_result, py::arg("path"), "The Result of any run file (InputError if it is not one).");
}

}  // namespace granrheo::python
