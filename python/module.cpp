// _granrheo: the compiled part of the Python package granrheo (python/granrheo/__init__.py
// re-exports it; docs/python.md).
#include "python/bindings.hpp"

#include <pybind11/stl.h>

#include <csignal>

#include "core/errors.hpp"

namespace granrheo::python {

struct SignalHandlersKept::Saved {
  struct sigaction interrupt {}, terminate {};
};

SignalHandlersKept::SignalHandlersKept() : saved_(new Saved) {
  sigaction(SIGINT, nullptr, &saved_->interrupt);
  sigaction(SIGTERM, nullptr, &saved_->terminate);
}

SignalHandlersKept::~SignalHandlersKept() {
  sigaction(SIGINT, &saved_->interrupt, nullptr);
  sigaction(SIGTERM, &saved_->terminate, nullptr);
  delete saved_;
}

void raise_interrupted(int signal, const std::string& what) {
  PyErr_SetString(PyExc_KeyboardInterrupt,
                  ("granrheo: interrupted by signal " + std::to_string(signal) + "; " + what).c_str());
  throw py::error_already_set();
}

void bind_errors(py::module_& m) {
  // granrheo.InputError(ValueError): the CLI's message, and key, value, allowed apart (None
  // where the message names none). granrheo.SimulationError(RuntimeError): a numerical limit.
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<SimulationError> simulation_error(m, "SimulationError", PyExc_RuntimeError);
  input_error.doc() =
      "A bad scene key, option or input file: the message names the key, the value and what is allowed; "
      ".key, .value and .allowed give them apart (None where not known apart).";
  simulation_error.doc() = "A numerical limit was exceeded during a run (overlap, unstable servo, a grain escaping).";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      const auto or_none = [](const std::string& s) { return s.empty() ? py::none() : py::object(py::str(s)); };
      py::object error = py::reinterpret_borrow<py::object>(input_error.ptr())(py::str(e.what()));
      error.attr("key") = or_none(e.key());
      error.attr("value") = or_none(e.value());
      error.attr("allowed") = or_none(e.allowed());
      PyErr_SetObject(input_error.ptr(), error.ptr());
    } catch (const SimulationError& e) {
      PyErr_SetString(simulation_error.ptr(), e.what());
    }
  });
}

}  // namespace granrheo::python

PYBIND11_MODULE(_granrheo, m) {
  namespace gp = granrheo::python;
  m.doc() = "granrheo: plane-shear DEM of grains with force-dependent friction, the mean field of its rheology, "
            "and the contact network (the compiled part; use `import granrheo`).";
  gp::bind_errors(m);
  gp::bind_scene(m);
  gp::bind_result(m);
  gp::bind_run(m);
  gp::bind_sweep(m);
  auto meanfield = m.def_submodule("meanfield", "The mean-field model (seed paper Sec. V, Eqs. 2-9).");
  gp::bind_meanfield(meanfield);
  auto network = m.def_submodule("network", "Contact-network analysis of a run's contact snapshots (SPEC §5).");
  gp::bind_network(network);
}
