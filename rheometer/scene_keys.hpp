#pragma once
// The declaration of a scene's keys (rheometer/scene_sections.cpp): each key once, with how it
// is read (type, range, field, the contradictions it can make) and how the resolved scene
// writes it. The schema (unknown keys, did-you-mean), the reading and the echo all come from
// these declarations (rheometer/scene.cpp).
#include <functional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "core/toml_reader.hpp"
#include "rheometer/scene.hpp"

namespace granrheo::rheometer {

/// One key of a section.
struct SceneKey {
  std::string name;
  /// Reads the key (absent: the field keeps its default) and refuses what contradicts the
  /// keys read before it. Null: the section's `read` reads it.
  std::function<void(const core::Reader&, Scene&)> read = nullptr;
  /// Writes "name = value  # comment" lines; may write nothing (a key not in force).
  /// Null: the section's `write` writes it.
  std::function<void(std::ostream&, const Scene&)> write = nullptr;
};

/// One table of the scene.
struct SceneSection {
  std::string path;                 ///< "" (top level), "grains", "drive.servo", ...
  int echo_rank = 0;                ///< place in the resolved scene (reading follows the list's order)
  std::vector<SceneKey> keys = {};
  std::vector<std::string> tables = {};  ///< sub-tables, themselves sections
  /// Whether the section applies to the scene read so far (its keys are read and written only then).
  std::function<bool(const Scene&)> in_force = nullptr;
  /// Contradictions checked before the keys are read, and what follows from them after.
  std::function<void(const core::Reader&, const Scene&)> before = nullptr;
  std::function<void(const core::Reader&, Scene&)> after = nullptr;
  /// For a section whose keys are read and written together (the friction registry's laws).
  std::function<void(const core::Reader&, Scene&)> read = nullptr;
  std::function<void(std::ostream&, const Scene&)> write = nullptr;
};

/// Every section, in the order they are read (later sections may depend on earlier ones).
const std::vector<SceneSection>& scene_sections();

// ---- key factories: `field` is a generic lambda [](auto& s) -> auto& { return s.x.y; } ----

/// A number in `range`; `comment` follows the value in the echo (e.g. "  # [m]").
template <class Field>
SceneKey number_key(std::string name, Field field, core::Range range, std::string comment = "") {
  return {name, [=](const core::Reader& r, Scene& s) { field(s) = r.number(name, field(s), range); },
          [=](std::ostream& o, const Scene& s) { o << name << " = " << core::toml_double(field(s)) << comment << "\n"; }};
}

template <class Field>
SceneKey boolean_key(std::string name, Field field, std::string comment = "") {
  return {name, [=](const core::Reader& r, Scene& s) { field(s) = r.boolean(name, field(s)); },
          [=](std::ostream& o, const Scene& s) { o << name << " = " << (field(s) ? "true" : "false") << comment << "\n"; }};
}

/// A number in `range`, or the string "auto" (stored as `automatic`, a value outside the range).
template <class Field>
SceneKey number_or_auto_key(std::string name, Field field, core::Range range, double automatic,
                            std::string comment = "") {
  return {name,
          [=](const core::Reader& r, Scene& s) {
            const toml::node* n = r.node(name);
            if (!n) return;
            if (const auto* str = n->as_string()) {
              if (str->get() != "auto")
                r.fail(name, r.assignment(name) + " is not allowed: allowed a number " + range.text() + ", or \"auto\"");
              field(s) = automatic;
            } else if (n->is_number()) {
              const double v = *r.number(name);
              if (!range.contains(v)) r.out_of_range(name, range.text() + ", or \"auto\"");
              field(s) = v;
            } else {
              r.wrong_type(name, "a number or \"auto\"");
            }
          },
          [=](std::ostream& o, const Scene& s) {
            if (field(s) == automatic) o << name << " = \"auto\"" << comment << "\n";
            else o << name << " = " << core::toml_double(field(s)) << comment << "\n";
          }};
}

/// One of `values` (a string in the file, an enum or a bool in the scene); `what` names it in messages.
template <class Field, class Value>
SceneKey choice_key(std::string name, std::string what, std::vector<std::pair<std::string, Value>> values, Field field,
                    std::string comment = "") {
  return {name,
          [=](const core::Reader& r, Scene& s) {
            std::vector<std::string> words;
            std::string fallback;
            for (const auto& [word, value] : values) {
              words.push_back(word);
              if (value == field(s)) fallback = word;
            }
            const std::string chosen = r.choice(name, what, words, fallback);
            for (const auto& [word, value] : values)
              if (word == chosen) field(s) = value;
          },
          [=](std::ostream& o, const Scene& s) {
            for (const auto& [word, value] : values)
              if (value == field(s)) o << name << " = " << core::quote(word) << comment << "\n";
          }};
}

}  // namespace granrheo::rheometer
