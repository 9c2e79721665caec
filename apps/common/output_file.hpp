#pragma once
// Atomic text output of the apps (core/atomic_file.hpp): written to PATH.tmpPID, flushed, then
// renamed onto PATH, so that an interrupted run never leaves a file that looks complete.
#include <functional>
#include <ostream>
#include <string>

#include "core/atomic_file.hpp"

namespace granrheo::apps {

inline void write_atomically(const std::string& path, const std::function<void(std::ostream&)>& body) {
  core::write_text_atomically(path, body);
}

}  // namespace granrheo::apps
