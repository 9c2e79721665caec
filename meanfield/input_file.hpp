#pragma once
// What the mean field's TOML input files (rheology files, force statistics files) share: the
// format line and version, unknown keys refused with the allowed ones, required numbers,
// covariance matrices.
// Every message names the file (the context) and the key.
#include <algorithm>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Dense>

#include "core/toml_reader.hpp"

namespace granrheo::meanfield::detail {

/// `kind` names the file in messages: "a rheology file".
inline void require_known_keys(const toml::table& table, const std::string& path, const std::vector<std::string>& allowed,
                               const core::Context& ctx, const std::string& kind) {
  for (const auto& [key, node] : table) {
    const std::string k(key.str());
    if (std::find(allowed.begin(), allowed.end(), k) != allowed.end()) continue;
    const auto near = core::closest(k, allowed);
    ctx.fail({core::dotted(path, k)}, core::dotted(path, k) + " is not a key of " + kind +
                                          (near ? ": did you mean " + core::dotted(path, *near) + "?"
                                                : ": allowed " + core::join(allowed)));
  }
}

inline double required_number(const core::Reader& r, std::string_view name, const core::Range& range,
                              const std::string& kind) {
  const auto v = r.number(name);
  if (!v) r.fail(name, r.key(name) + " is missing: " + kind + " gives it (" + range.text() + ")");
  if (!range.contains(*v)) r.out_of_range(name, range.text());
  return *v;
}

/// format = "<format>" and version = <version> at the top of the file.
inline void require_format(const core::Reader& top, const core::Context& ctx, const std::string& format,
                           std::int64_t version, const std::string& kind) {
  if (top.string("format").value_or("") != format)
    ctx.fail({"format"}, "format = " + (top.has("format") ? core::show(*top.node("format")) : std::string("(missing)")) +
                             ": " + kind + " has format = \"" + format + "\"");
  if (top.integer("version").value_or(0) != version)
    ctx.fail({"version"}, "version " + (top.has("version") ? core::show(*top.node("version")) : std::string("(missing)")) +
                              " is not read by this granrheo: allowed " + std::to_string(version));
}

/// An n x n covariance: symmetric, finite, with a nonnegative diagonal and no negative
/// eigenvalue beyond round-off.
inline Eigen::MatrixXd read_covariance(const core::Reader& r, std::string_view name, int n) {
  const auto rows = r.number_rows(name);
  if (!rows) return Eigen::MatrixXd::Zero(n, n);  // no covariance given: exact values
  const std::string shape = std::to_string(n) + " x " + std::to_string(n);
  if (static_cast<int>(rows->size()) != n) r.fail(name, r.assignment(name) + " is not " + shape);
  Eigen::MatrixXd m(n, n);
  for (int i = 0; i < n; ++i) {
    if (static_cast<int>((*rows)[i].size()) != n) r.fail(name, r.assignment(name) + " is not " + shape);
    for (int j = 0; j < n; ++j) {
      m(i, j) = (*rows)[i][j];
      if (!std::isfinite(m(i, j))) r.fail(name, r.assignment(name) + " has a value that is not finite");
    }
  }
  const double scale = m.cwiseAbs().maxCoeff();
  if ((m - m.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale)
    r.fail(name, r.assignment(name) + " is not symmetric: a covariance is");
  if (scale > 0.0) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (m + m.transpose()));
    if (eig.eigenvalues().minCoeff() < -1e-9 * scale)
      r.fail(name, r.assignment(name) + " has a negative eigenvalue " + core::format_double(eig.eigenvalues().minCoeff()) +
                       ": a covariance is positive semi-definite");
  }
  return m;
}

}  // namespace granrheo::meanfield::detail
