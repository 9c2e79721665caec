#include "core/atomic_file.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <system_error>

#include "core/errors.hpp"

namespace granrheo::core {

std::string temporary_path_for(const std::string& path, const std::string& suffix) {
  return path + ".tmp" + std::to_string(::getpid()) + suffix;
}

void replace_atomically(const std::string& path, const std::function<void(const std::string&)>& write,
                        const std::string& what, const std::string& suffix) {
  const std::string tmp = temporary_path_for(path, suffix);
  const auto remove_temporary = [&] {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
  };
  try {
    write(tmp);
    std::filesystem::rename(tmp, path);
  } catch (const std::system_error& e) {
    remove_temporary();
    throw InputError(what + " " + path + " cannot be written: " + e.what());
  } catch (...) {
    remove_temporary();
    throw;
  }
}

void write_text_atomically(const std::string& path, const std::function<void(std::ostream&)>& body,
                           const std::string& what) {
  replace_atomically(
      path,
      [&](const std::string& tmp) {
        std::ofstream out(tmp, std::ios::trunc);
        if (!out) throw InputError(what + " " + path + " cannot be written: check the directory exists and is writable");
        body(out);
        out.flush();
        if (!out) throw InputError(what + " " + path + ": write failed (disk full?)");
      },
      what);
}

}  // namespace granrheo::core
