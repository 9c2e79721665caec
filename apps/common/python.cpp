#include "apps/common/python.hpp"

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>

#include "core/atomic_file.hpp"

#ifndef GRANRHEO_SOURCE_DIR
#define GRANRHEO_SOURCE_DIR "."
#endif

namespace granrheo::apps {
namespace {

std::string shell_quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

std::string script_path(const std::string& name) { return std::string(GRANRHEO_SOURCE_DIR) + "/apps/scripts/" + name; }

int run_python_plot(const std::string& script, std::vector<std::string> args, std::size_t picture_argument,
                    const std::string& picture) {
  struct Failed {
    int status;
  };
  try {
    core::replace_atomically(
        picture,
        [&](const std::string& tmp) {
          args.at(picture_argument) = tmp;
          if (const int rc = run_python_script(script, args); rc != 0) throw Failed{rc};
        },
        "picture", std::filesystem::path(picture).extension().string());
  } catch (const Failed& f) {
    return f.status;
  }
  return 0;
}

int run_python_script(const std::string& script, const std::vector<std::string>& args) {
  std::string cmd = "bash " + shell_quoted(script_path("granrheo-python")) + " " + shell_quoted(script_path(script));
  for (const auto& a : args) cmd += " " + shell_quoted(a);
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

}  // namespace granrheo::apps
