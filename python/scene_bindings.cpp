// granrheo.Scene (python/scene.hpp): load, from_toml, item access by dotted key, unset, to_toml.
#include <pybind11/stl.h>

#include <sstream>

#include <toml++/toml.h>

#include "core/errors.hpp"
#include "core/toml_reader.hpp"
#include "python/bindings.hpp"
#include "python/scene.hpp"
#include "python/toml_text.hpp"

namespace granrheo::python {

PyScene::PyScene(std::string text, std::string source) : text_(std::move(text)), source_(std::move(source)) { apply({}); }

void PyScene::apply(std::vector<std::string> overrides) {
  scene_ = rheometer::parse_scene(text_, source_, overrides);  // throws before anything changes
  overrides_ = std::move(overrides);
}

void PyScene::set(const std::string& key, const std::string& toml_value) {
  auto next = overrides_;
  next.push_back(key + "=" + toml_value);
  apply(std::move(next));
}

void PyScene::unset(const std::string& key) {
  auto next = overrides_;
  next.push_back("~" + key);
  apply(std::move(next));
}

namespace {

py::object to_python(const toml::node& n) {
  if (const auto* t = n.as_table()) {
    py::dict d;
    for (const auto& [k, v] : *t) d[py::str(std::string(k.str()))] = to_python(v);
    return d;
  }
  if (const auto* a = n.as_array()) {
    py::list l;
    for (const auto& v : *a) l.append(to_python(v));
    return l;
  }
  if (const auto* s = n.as_string()) return py::str(s->get());
  if (const auto* i = n.as_integer()) return py::int_(i->get());
  if (const auto* f = n.as_floating_point()) return py::float_(f->get());
  if (const auto* b = n.as_boolean()) return py::bool_(b->get());
  return py::none();
}

/// The value at a dotted key of the scene as understood; KeyError when it has none.
py::object item(const PyScene& s, const std::string& key) {
  const toml::table root = toml::parse(s.to_toml());
  const toml::node* n = &root;
  std::size_t start = 0;
  while (n) {
    const auto dot = key.find('.', start);
    const std::string part = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    const auto* t = n->as_table();
    n = t ? t->get(part) : nullptr;
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  if (!n) throw py::key_error(key + " is not set in this scene (scene.to_toml() shows every key in force)");
  return to_python(*n);
}

std::string read_text(const std::string& path) { return core::read_text_file(path); }

}  // namespace

void bind_scene(py::module_& m) {
  py::class_<PyScene>(m, "Scene",
                      "A shear-cell scene (docs/scene.md): TOML with lengths of the cell in grain diameters (keys "
                      "ending in _d) and everything else SI. Item access by dotted key, validated as the CLI does.")
      .def_static("load", [](const std::string& path) { return PyScene(read_text(path), path); }, py::arg("path"),
                  "The scene of a TOML file; InputError naming the key for anything the CLI would refuse.")
      .def_static("from_toml", [](const std::string& text, const std::string& source) { return PyScene(text, source); },
                  py::arg("text"), py::arg("source") = "<string>", "A scene from TOML text (`source` names it in messages).")
      .def("__getitem__", &item, py::arg("key"), "The value at a dotted key (a table as a dict); KeyError if unset.")
      .def("__setitem__",
           [](PyScene& s, const std::string& key, const py::handle& value) { s.set(key, toml_text(value, key)); },
           py::arg("key"), py::arg("value"),
           "Sets a dotted key (a dict replaces the whole table, as --set KEY={...}); InputError if the CLI would refuse it.")
      .def("__contains__",
           [](const PyScene& s, const std::string& key) {
             try {
               item(s, key);
               return true;
             } catch (const py::key_error&) {
               return false;
             }
           })
      .def("unset", &PyScene::unset, py::arg("key"), "Removes a key or table, as if the file did not have it (--unset).")
      .def("to_toml", &PyScene::to_toml, "The scene as understood: every key in force written out.")
      .def("copy", [](const PyScene& s) { return PyScene(s); }, "An independent copy.")
      .def("__copy__", [](const PyScene& s) { return PyScene(s); })
      .def("__deepcopy__", [](const PyScene& s, const py::dict&) { return PyScene(s); })
      .def_property_readonly("source", &PyScene::source, "Where the scene came from (for messages).")
      .def_property_readonly("overrides", &PyScene::overrides, "The changes made from Python, as --set/--unset texts.")
      .def("__repr__", [](const PyScene& s) {
        return "<granrheo.Scene from " + s.source() + (s.overrides().empty() ? "" : " with " + std::to_string(s.overrides().size()) + " changes") + ">";
      });
}

}  // namespace granrheo::python
