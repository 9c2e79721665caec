// granrheo.sweep's compiled part: a sweep file or a dict in its format (docs/sweep.md) run as
// `granrheo sweep` runs it (points as child processes of the build's executable, resumable,
// failures recorded), returning the output folder whose index granrheo/__init__.py reads.
#include <pybind11/stl.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "apps/sweep/sweep_runner.hpp"
#include "apps/sweep/sweep_spec.hpp"
#include "core/atomic_file.hpp"
#include "core/errors.hpp"
#include "python/bindings.hpp"
#include "python/scene.hpp"
#include "python/toml_text.hpp"

namespace granrheo::python {

namespace {

namespace fs = std::filesystem;

/// The spec of a dict: its scene a path (relative to the working directory) or a granrheo.Scene
/// (written to OUT/scene.toml).
apps::SweepSpec dict_spec(py::dict d, const std::string& out) {
  const std::string output = !out.empty() ? out : d.contains("output") ? py::str(d["output"]).cast<std::string>() : "";
  if (output.empty())
    throw InputError("sweep: out = None and the dict has no 'output' is invalid: allowed an output folder", "out", "None",
                     "an output folder (out=... or the dict's 'output')");
  d = py::dict(d);  // a copy: the scene entry may change
  if (d.contains("scene") && py::isinstance<PyScene>(d["scene"])) {
    fs::create_directories(output);
    const std::string path = (fs::path(output) / "scene.toml").string();
    const std::string text = d["scene"].cast<const PyScene&>().to_toml();
    core::replace_atomically(path, [&](const std::string& tmp) { std::ofstream(tmp) << text; }, "sweep scene");
    d["scene"] = fs::absolute(path).string();
  }
  return apps::parse_sweep(toml_document(d, "sweep"), "<sweep dict>", fs::current_path().string(), output);
}

/// Runs the sweep; returns its output folder. KeyboardInterrupt when interrupted.
std::string sweep(const py::object& spec_or_path, int jobs, int threads, const std::string& out, bool retry_failed,
                  bool verbose) {
  const apps::SweepSpec spec = py::isinstance<py::dict>(spec_or_path)
                                   ? dict_spec(spec_or_path.cast<py::dict>(), out)
                                   : apps::load_sweep(py::str(spec_or_path).cast<std::string>(), out);
  apps::SweepOptions o;
  o.jobs = jobs, o.threads = threads, o.retry_failed = retry_failed;
  const char* exe = std::getenv("GRANRHEO_EXECUTABLE");
  o.executable = exe && *exe ? exe : GRANRHEO_EXECUTABLE;
  if (!fs::exists(o.executable))
    throw InputError("sweep: the granrheo executable " + o.executable +
                         " is missing: allowed the build's bin/granrheo (rebuild, or set GRANRHEO_EXECUTABLE)",
                     "GRANRHEO_EXECUTABLE", o.executable, "an existing granrheo executable");
  std::ostringstream quiet;
  int status = 0;
  {
    SignalHandlersKept python_handlers;
    py::gil_scoped_release no_gil;
    status = apps::run_sweep(spec, o, verbose ? static_cast<std::ostream&>(std::cout) : quiet);
  }
  if (status >= 128) raise_interrupted(status - 128, "the finished points are kept; the same call resumes the sweep");
  return spec.output;
}

}  // namespace

void bind_sweep(py::module_& m) {
  m.def("_sweep", &sweep, py::arg("spec"), py::arg("jobs") = 0, py::arg("threads") = 0, py::arg("out") = "",
        py::arg("retry_failed") = false, py::arg("verbose") = false);
}

}  // namespace granrheo::python
