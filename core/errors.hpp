#pragma once
// Typed errors. InputError: a user mistake (bad parameter or scene key); the message names
// the key, the value and what is allowed, and where the thrower knows them they are also kept
// apart (key(), value(), allowed(): for the Python API's exception). SimulationError: a
// numerical limit was exceeded during a run; the message names the grain or contact and the
// quantity.
#include <sstream>
#include <stdexcept>
#include <string>

namespace granrheo {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  InputError(const std::string& message, std::string key, std::string value, std::string allowed)
      : std::runtime_error(message), key_(std::move(key)), value_(std::move(value)), allowed_(std::move(allowed)) {}

  /// The dotted key or option at fault ("" when the message names none apart).
  const std::string& key() const { return key_; }
  /// The value given, as written ("" when absent or not known apart).
  const std::string& value() const { return value_; }
  /// What is allowed instead ("" when not known apart).
  const std::string& allowed() const { return allowed_; }

 private:
  std::string key_, value_, allowed_;
};

class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Throws InputError "<key> = <value>: <allowed>" unless `ok`.
template <class T>
void require(bool ok, const std::string& key, const T& value, const std::string& allowed) {
  if (ok) return;
  std::ostringstream shown;
  shown.precision(10);
  shown << value;
  throw InputError(key + " = " + shown.str() + " is invalid: allowed " + allowed, key, shown.str(), allowed);
}

}  // namespace granrheo
