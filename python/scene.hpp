#pragma once
// granrheo.Scene: a scene (docs/scene.md) as its TOML text plus the dotted-key overrides set
// from Python, validated by the same reader as the CLI at every change.
#include <string>
#include <vector>

#include "rheometer/scene.hpp"

namespace granrheo::python {

class PyScene {
 public:
  /// `source` names the text in messages (the file's path, or "<string>").
  PyScene(std::string text, std::string source);

  /// Sets `key` to a value given as TOML text (`scene["friction.mu"] = 0.2` passes "0.2").
  void set(const std::string& key, const std::string& toml_value);
  /// Removes `key` (or a table), as if the text did not have it.
  void unset(const std::string& key);
  /// The scene as understood, every key written out.
  std::string to_toml() const { return rheometer::scene_to_toml(scene_); }
  const rheometer::Scene& scene() const { return scene_; }
  const std::string& source() const { return source_; }
  const std::vector<std::string>& overrides() const { return overrides_; }

 private:
  void apply(std::vector<std::string> overrides);

  std::string text_, source_;
  std::vector<std::string> overrides_;  ///< "key=value" and "~key", in order
  rheometer::Scene scene_;
};

}  // namespace granrheo::python
