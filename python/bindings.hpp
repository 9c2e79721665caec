#pragma once
// The pieces of the Python module _granrheo (module.cpp puts them together). Each bind_*
// adds one part: scenes, runs, results, sweeps, the mean field, the network analysis.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <algorithm>
#include <string>
#include <vector>

namespace granrheo::python {

namespace py = pybind11;

void bind_errors(py::module_& m);
void bind_scene(py::module_& m);
void bind_result(py::module_& m);
void bind_run(py::module_& m);
void bind_sweep(py::module_& m);
void bind_meanfield(py::module_& m);
void bind_network(py::module_& m);

/// A numpy array (a copy) of a vector.
template <class T>
py::array_t<T> to_array(const std::vector<T>& v) {
  py::array_t<T> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

/// An N x 3 numpy array (a copy) of rows of three.
template <class Row>
py::array_t<double> to_rows3(const std::vector<Row>& v) {
  py::array_t<double> a({static_cast<py::ssize_t>(v.size()), py::ssize_t{3}});
  double* out = a.mutable_data();
  for (const auto& r : v) out[0] = r[0], out[1] = r[1], out[2] = r[2], out += 3;
  return a;
}

/// Python's signal handlers are put back when this goes out of scope: a run or a sweep
/// installs granrheo's own SIGINT and SIGTERM handlers (stop after the step, write what was
/// measured) while it runs.
class SignalHandlersKept {
 public:
  SignalHandlersKept();
  ~SignalHandlersKept();
  SignalHandlersKept(const SignalHandlersKept&) = delete;
  SignalHandlersKept& operator=(const SignalHandlersKept&) = delete;

 private:
  struct Saved;
  Saved* saved_;
};

/// Raises KeyboardInterrupt naming the signal and what was written, after an interrupted run.
[[noreturn]] void raise_interrupted(int signal, const std::string& what);

}  // namespace granrheo::python
