// Python values as TOML text (python/toml_text.hpp).
#include "python/toml_text.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

#include <toml++/toml.h>

#include "core/errors.hpp"

namespace granrheo::python {

namespace {

std::string quoted(const std::string& s) {
  std::ostringstream o;
  o << toml::value<std::string>(s);
  return o.str();
}

std::string float_text(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, x);  // shortest round trip
  std::string s(buf, end);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";  // stays a float in TOML
  return s;
}

}  // namespace

std::string toml_text(const py::handle& v, const std::string& key, const std::string& context) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(v)) return py::str(v).cast<std::string>();
  if (py::isinstance<py::str>(v)) return quoted(v.cast<std::string>());
  if (py::isinstance<py::dict>(v)) {
    std::string s = "{";
    bool first = true;
    for (const auto& [k, x] : v.cast<py::dict>()) {
      const std::string name = py::str(k).cast<std::string>();
      s += (first ? "" : ", ") + quoted(name) + " = " + toml_text(x, key.empty() ? name : key + "." + name, context);
      first = false;
    }
    return s + "}";
  }
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v) || py::hasattr(v, "tolist")) {
    const py::object items = py::hasattr(v, "tolist") ? v.attr("tolist")() : py::reinterpret_borrow<py::object>(v);
    if (!py::isinstance<py::list>(items) && !py::isinstance<py::tuple>(items))
      return toml_text(items, key, context);  // a numpy scalar's tolist() is a Python scalar
    std::string s = "[";
    bool first = true;
    for (const auto& x : items) s += (first ? "" : ", ") + toml_text(x, key, context), first = false;
    return s + "]";
  }
  if (py::hasattr(v, "__index__")) return py::str(py::int_(py::reinterpret_borrow<py::object>(v))).cast<std::string>();
  if (py::hasattr(v, "__float__")) return float_text(py::float_(py::reinterpret_borrow<py::object>(v)).cast<double>());
  const std::string type = py::str(py::type::handle_of(v).attr("__name__")).cast<std::string>();
  const std::string shown = py::repr(v).cast<std::string>();
  throw InputError((context.empty() ? "" : context + ": ") + key + " = " + shown +
                       " is invalid: allowed a bool, int, float, str, dict (a table) or list",
                   key, shown, "a bool, int, float, str, dict or list (not " + type + ")");
}

std::string toml_document(const py::dict& entries, const std::string& context) {
  std::string s;
  for (const auto& [k, x] : entries) {
    const std::string name = py::str(k).cast<std::string>();
    s += quoted(name) + " = " + toml_text(x, name, context) + "\n";
  }
  return s;
}

}  // namespace granrheo::python
