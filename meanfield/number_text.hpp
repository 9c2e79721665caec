#pragma once
// Short text of a number for messages ("0.454", "1e-05"), where std::to_string gives "0.454000".
#include <sstream>
#include <string>

namespace granrheo::meanfield::detail {

inline std::string number_text(double value) {
  std::ostringstream s;
  s.precision(6);
  s << value;
  return s.str();
}

}  // namespace granrheo::meanfield::detail
