#pragma once
// The message of the error (InputError unless said) that f throws, or "no error".
#include <string>

#include "core/errors.hpp"

namespace granrheo::testing {

template <class Error = InputError>
std::string message_of(const auto& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace granrheo::testing
