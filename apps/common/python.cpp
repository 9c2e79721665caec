#include "apps/common/python.hpp"

#include <sys/wait.h>

#include <cstdlib>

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

int run_python_script(const std::string& script, const std::vector<std::string>& args) {
  std::string cmd = "bash " + shell_quoted(script_path("granrheo-python")) + " " + shell_quoted(script_path(script));
  for (const auto& a : args) cmd += " " + shell_quoted(a);
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

}  // namespace granrheo::apps
