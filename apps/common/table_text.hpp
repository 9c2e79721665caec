#pragma once
// What the apps' tables (sweep index, figure data) write: CSV fields and numbers, and UTF-8
// text attributes in HDF5.
#include <H5Cpp.h>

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

/// Variable-length UTF-8 HDF5 strings.
inline const H5::StrType& h5_text_type() {
  static const H5::StrType t = [] {
    H5::StrType s(H5::PredType::C_S1, H5T_VARIABLE);
    s.setCset(H5T_CSET_UTF8);
    return s;
  }();
  return t;
}

inline void write_text_attribute(const H5::H5Object& o, const char* name, const std::string& v) {
  H5::Attribute a = o.createAttribute(name, h5_text_type(), H5::DataSpace(H5S_SCALAR));
  const char* c = v.c_str();
  a.write(h5_text_type(), &c);
}

}  // namespace granrheo::apps
