// granrheo.run: one run of a scene, as `granrheo run` makes it (same result file, checkpoints
// and interrupted file), silent unless given a progress callable, without the GIL while it runs.
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <csignal>
#include <optional>

#include "apps/run/run_and_write.hpp"
#include "meanfield/coulombian_rheology.hpp"
#include "python/bindings.hpp"
#include "python/result.hpp"
#include "python/scene.hpp"
#include "rheometer/interrupt.hpp"

namespace granrheo::python {

namespace {

PyResult run(const PyScene& s, const py::object& progress, std::optional<int> threads, std::optional<std::string> output,
             bool resume) {
  rheometer::Scene scene = s.scene();
  if (threads) {
    if (*threads < 1) throw InputError("threads = " + std::to_string(*threads) + " is invalid: allowed >= 1 (None: the scene's)",
                                       "threads", std::to_string(*threads), ">= 1");
    scene.threads = *threads;
  }
  if (output) scene.output.file = *output;
  apps::require_output_folder(scene);

  rheometer::RunHooks hooks{.progress = {}, .jamming_fraction = meanfield::paper_jamming_fraction};
  // A callable that raises stops the run as an interrupt would; its exception is raised after
  // the interrupted file is written.
  std::optional<py::error_already_set> raised;
  if (!progress.is_none()) {
    hooks.progress = [&](const rheometer::RunProgress& p) {
      py::gil_scoped_acquire gil;
      if (raised) return;
      try {
        progress(p);
      } catch (py::error_already_set& e) {
        raised.emplace(std::move(e));
        rheometer::request_stop(SIGINT);
      }
    };
  }
  apps::WrittenRun w;
  {
    SignalHandlersKept python_handlers;
    rheometer::install_interrupt_handlers();
    py::gil_scoped_release no_gil;
    w = apps::run_and_write(scene, resume, hooks);
  }
  if (raised) throw std::move(*raised);
  if (w.outcome.interrupted_by != 0)
    raise_interrupted(w.outcome.interrupted_by, "wrote " + w.written + " (status interrupted) and the checkpoint " +
                                                    w.checkpoint + "; continue with granrheo.run(scene, resume=True)");
  // w.status is 0, or kResultElsewhere when the record went to a fallback (w.written names it).
  return result_of_run(std::move(w.outcome.record), w.written, w.outcome.stop_reason, w.outcome.warnings);
}

}  // namespace

void bind_run(py::module_& m) {
  py::class_<rheometer::RunProgress>(m, "Progress", "What a progress callable receives, every run.progress_seconds.")
      .def_readonly("stage", &rheometer::RunProgress::stage, "'compression' or 'shear'")
      .def_readonly("strain", &rheometer::RunProgress::strain, "[-] reached")
      .def_readonly("target_strain", &rheometer::RunProgress::target_strain, "[-]")
      .def_readonly("wall_seconds", &rheometer::RunProgress::wall_seconds, "[s]")
      .def_readonly("eta_seconds", &rheometer::RunProgress::eta_seconds, "[s] estimated wall time left")
      .def_readonly("pressure", &rheometer::RunProgress::pressure, "[Pa] on the top plate, running")
      .def_readonly("mu", &rheometer::RunProgress::mu, "[-] running tau/P")
      .def_readonly("volume_fraction", &rheometer::RunProgress::volume_fraction, "[-] running central phi")
      .def_readonly("inertial_number", &rheometer::RunProgress::inertial_number, "[-] running I")
      .def("__repr__", [](const rheometer::RunProgress& p) {
        return py::str("<granrheo.Progress {} strain {:.3g}/{:.3g} mu {:.4g} phi {:.4g}>")
            .format(p.stage, p.strain, p.target_strain, p.mu, p.volume_fraction)
            .cast<std::string>();
      });

  m.def("_run", &run, py::arg("scene"), py::arg("progress") = py::none(), py::arg("threads") = py::none(),
        py::arg("output") = py::none(), py::arg("resume") = false);
}

}  // namespace granrheo::python
