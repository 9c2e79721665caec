#pragma once
// The scene overrides every scene-taking subcommand accepts: --unset KEY (applied first, as if
// the file did not have the key) and --set KEY=VALUE (then, in order). See docs/scene.md.
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace granrheo::apps {

struct SceneOverrides {
  std::vector<std::string> set;    ///< "section.key=value"
  std::vector<std::string> unset;  ///< "section.key"

  /// In the form rheometer::load_scene takes: removals ("~key") first, then the sets.
  std::vector<std::string> list() const {
    std::vector<std::string> out;
    for (const auto& k : unset) out.push_back("~" + k);
    out.insert(out.end(), set.begin(), set.end());
    return out;
  }
};

inline void add_scene_overrides(CLI::App* cmd, SceneOverrides& o) {
  cmd->add_option("--set", o.set,
                  "override a scene key: section.key=value, or a whole table: "
                  "friction={law=\"tanh\", critical_force_pd2=0.1} (repeatable)");
  cmd->add_option("--unset", o.unset, "remove a scene key or table before the --set overrides (repeatable)");
}

}  // namespace granrheo::apps
