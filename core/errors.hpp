#pragma once
// Typed errors. InputError: a user mistake (bad parameter or scene key); the message names
// the key, the value and what is allowed. SimulationError: a numerical limit was exceeded
// during a run; the message names the grain or contact and the quantity.
#include <sstream>
#include <stdexcept>
#include <string>

namespace granrheo {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Throws InputError "<key> = <value>: <allowed>" unless `ok`.
template <class T>
void require(bool ok, const std::string& key, const T& value, const std::string& allowed) {
  if (ok) return;
  std::ostringstream msg;
  msg.precision(10);
  msg << key << " = " << value << " is invalid: allowed " << allowed;
  throw InputError(msg.str());
}

}  // namespace granrheo
