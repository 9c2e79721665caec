#pragma once
// The message of the InputError that f throws, or "no error".
#include <string>

#include "core/errors.hpp"

namespace granrheo::testing {

inline std::string message_of(const auto& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace granrheo::testing
