#pragma once
// What the apps' tables (sweep index, figure data) write: CSV fields and numbers, and UTF-8
// fixed-length text attributes in HDF5.
#include <H5Cpp.h>

#include "core/h5_layer.hpp"

#include <charconv>
#include <cmath>
#include <string>

namespace granrheo::apps {

/// A CSV field, quoted (with doubled quotes) when it holds a comma, a quote or a newline.
inline std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

/// The shortest text that reads back as `v`; empty for NaN (a missing value).
inline std::string csv_number(double v) {
  if (std::isnan(v)) return "";
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc{} ? std::string(buf, end) : "";
}

/// A text attribute: a fixed-length UTF-8 string (core/h5_layer.hpp).
inline void write_text_attribute(const H5::H5Object& o, const char* name, const std::string& v) {
  core::h5::write_text(o, name, v);
}

}  // namespace granrheo::apps
