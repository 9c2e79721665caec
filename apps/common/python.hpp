#pragma once
// Running granrheo's Python scripts (plots, checks) with the interpreter that
// apps/scripts/granrheo-python chooses: the one place that decides which Python is used.
#include <string>
#include <vector>

namespace granrheo::apps {

/// [path] apps/scripts/<name> in the source tree this binary was built from.
std::string script_path(const std::string& name);

/// Runs apps/scripts/<script> with `args` through granrheo-python; returns its exit status
/// (1 with granrheo-python's message on stderr when no usable Python exists).
int run_python_script(const std::string& script, const std::vector<std::string>& args);

/// A picture drawn by a script: args[picture_argument] is replaced by a temporary beside
/// `picture` (same extension, so that matplotlib knows the format), renamed onto `picture`
/// when the script succeeds and removed when it fails; returns the script's exit status.
int run_python_plot(const std::string& script, std::vector<std::string> args, std::size_t picture_argument,
                    const std::string& picture);

}  // namespace granrheo::apps
