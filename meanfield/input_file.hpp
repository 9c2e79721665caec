#pragma once
// What the mean field's TOML input files (rheology files, force statistics files) share: the
// format line and version, unknown keys refused with the allowed ones, required numbers.
// Every message names the file (the context) and the key.
#include <algorithm>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/toml_reader.hpp"

namespace granrheo::meanfield::detail {

/// `kind` names the file in messages: "a rheology file".
inline void require_known_keys(const toml::table& table, const std::string& path, const std::vector<std::string>& allowed,
                               const core::Context& ctx, const std::string& kind) {
  for (const auto& [key, node] : table) {
    const std::string k(key.str());
    if (std::find(allowed.begin(), allowed.end(), k) != allowed.end()) continue;
    const auto near = core::closest(k, allowed);
    ctx.fail({core::dotted(path, k)}, core::dotted(path, k) + " is not a key of " + kind +
                                          (near ? ": did you mean " + core::dotted(path, *near) + "?"
                                                : ": allowed " + core::join(allowed)));
  }
}

inline double required_number(const core::Reader& r, std::string_view name, const core::Range& range,
                              const std::string& kind) {
  const auto v = r.number(name);
  if (!v) r.fail(name, r.key(name) + " is missing: " + kind + " gives it (" + range.text() + ")");
  if (!range.contains(*v)) r.out_of_range(name, range.text());
  return *v;
}

/// format = "<format>" and version = <version> at the top of the file.
inline void require_format(const core::Reader& top, const core::Context& ctx, const std::string& format,
                           std::int64_t version, const std::string& kind) {
  if (top.string("format").value_or("") != format)
    ctx.fail({"format"}, "format = " + (top.has("format") ? core::show(*top.node("format")) : std::string("(missing)")) +
                             ": " + kind + " has format = \"" + format + "\"");
  if (top.integer("version").value_or(0) != version)
    ctx.fail({"version"}, "version " + (top.has("version") ? core::show(*top.node("version")) : std::string("(missing)")) +
                              " is not read by this granrheo: allowed " + std::to_string(version));
}

}  // namespace granrheo::meanfield::detail
