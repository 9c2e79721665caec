#pragma once
// Atomic output: write to PATH.tmpPID, flush, then rename onto PATH, so that an interrupted run
// never leaves a file that looks complete.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "core/errors.hpp"

namespace granrheo::apps {

inline void write_atomically(const std::string& path, const std::function<void(std::ostream&)>& body) {
  // The process id makes the temporary name unique, so that processes writing the same
  // file at once (MPI ranks of a figure) never share one.
  const std::string tmp = path + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) throw InputError("output file " + path + " cannot be written: check the directory exists and is writable");
    body(out);
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw InputError("output file " + path + ": write failed (disk full?)");
    }
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace granrheo::apps
