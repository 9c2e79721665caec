// Scene files: TOML in, a validated Scene out (docs/scene.md is the reference of every key).
// Every mistake is an InputError with one line that names the file, the dotted key, the value
// and what is allowed.
#include "rheometer/scene.hpp"

#include "rheometer/engine_capabilities.hpp"
#include "rheometer/scene_keys.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <optional>
#include <sstream>
#include <toml++/toml.h>
#include <utility>

#include "contact/model_choice.hpp"
#include "core/errors.hpp"
#include "core/toml_reader.hpp"

namespace granrheo::rheometer {
namespace {

using core::Context;
using core::format_double;
using core::join;
using core::one_line;
using core::quote;
using core::Range;
using core::Reader;
using core::TableSchema;
using core::toml_double;

// ----------------------------------------------------------------------------------------
// The keys a scene may hold

/// The keys a scene may hold: the declarations' names (rheometer/scene_sections.cpp).
const std::vector<TableSchema>& schema() {
  static const std::vector<TableSchema> tables = [] {
    std::vector<TableSchema> t;
    for (const SceneSection& section : scene_sections()) {
      TableSchema table{section.path, {}, section.tables};
      for (const SceneKey& k : section.keys) table.keys.push_back(k.name);
      t.push_back(std::move(table));
    }
    return t;
  }();
  return tables;
}

/// Keys people reach for that live elsewhere.
std::optional<std::string> moved_key(std::string_view full) {
  if (full == "material.density") return "grains.density";
  if (full == "grains.youngs_modulus" || full == "grains.poisson_ratio" ||
      full == "grains.restitution")
    return "material." + std::string(full.substr(7));
  if (full == "friction.mu_p") return "friction.mu";
  return std::nullopt;
}

/// The reader of a section's table ("drive.servo": [drive]'s table servo).
Reader section_reader(const Reader& r, std::string_view path) {
  if (path.empty()) return r;
  const std::size_t dot = path.find('.');
  return section_reader(r.table(path.substr(0, dot)), dot == std::string_view::npos ? "" : path.substr(dot + 1));
}

void read_section(const SceneSection& section, const Reader& r, Scene& s) {
  if (section.in_force && !section.in_force(s)) return;
  if (section.before) section.before(r, s);
  if (section.read) section.read(r, s);
  else
    for (const SceneKey& k : section.keys) k.read(r, s);
  if (section.after) section.after(r, s);
}

}  // namespace

Scene parse_scene(std::string_view text, std::string_view source, const std::vector<std::string>& overrides) {
  Context ctx{std::string(source)};
  toml::table root = core::parse_toml(text, source);
  for (const auto& o : overrides) core::apply_override(root, o, ctx);
  core::check_unknown_keys(root, schema(), ctx, moved_key);

  Scene s;
  s.source = std::string(source);
  const Reader top(ctx, &root, "");
  for (const SceneSection& section : scene_sections()) read_section(section, section_reader(top, section.path), s);
  // What the engine's capability row excludes is refused here, before anything runs.
  if (const auto refusal = engine_refusal(s, s.engine.kind)) {
    std::vector<std::string_view> keys(refusal->keys.begin(), refusal->keys.end());
    switch (keys.size()) {
      case 2: ctx.fail({keys[0], keys[1]}, refusal->message);
      default: ctx.fail({keys[0], keys[1], keys[2]}, refusal->message);
    }
  }
  return s;
}

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  return parse_scene(core::read_text_file(path), path, overrides);
}

std::string scene_to_toml(const Scene& s) {
  std::ostringstream o;
  o << "# granrheo scene, resolved: every key written out (docs/scene.md)\n";
  if (!s.source.empty()) o << "# read from " << one_line(s.source) << "\n";
  std::vector<const SceneSection*> order;
  for (const SceneSection& section : scene_sections()) order.push_back(&section);
  std::stable_sort(order.begin(), order.end(), [](const auto* a, const auto* b) { return a->echo_rank < b->echo_rank; });
  for (const SceneSection* section : order) {
    if (section->in_force && !section->in_force(s)) continue;
    if (!section->path.empty()) o << "\n[" << section->path << "]\n";
    if (section->write) section->write(o, s);
    else
      for (const SceneKey& k : section->keys) k.write(o, s);
  }
  return o.str();
}

}  // namespace granrheo::rheometer
