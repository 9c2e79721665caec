#pragma once
// Python values as TOML text: one conversion for a scene's `scene[key] = value` (the text of
// --set KEY=TEXT) and for a sweep given as a dict (the text of a sweep file).
#include <string>

#include "python/bindings.hpp"

namespace granrheo::python {

/// A Python value as TOML text: bool, int, float (numpy scalars too), str, dict (an inline
/// table, in the dict's order), list, tuple or numpy array (an array). InputError naming `key`
/// for anything else; `context` ("sweep", or "" for a scene) begins its message.
std::string toml_text(const py::handle& value, const std::string& key, const std::string& context = "");

/// A dict as a TOML document: one `key = value` line per entry, in the dict's order.
std::string toml_document(const py::dict& entries, const std::string& context);

}  // namespace granrheo::python
