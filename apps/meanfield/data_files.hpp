#pragma once
// Plain-text inputs of `granrheo meanfield`: constant-mu_p rheology data for the fits and
// tabulated friction laws. Numbers separated by commas or blanks, '#' starts a comment, and a
// first line that is not numeric is taken as a header.
#include <string>
#include <vector>

#include "contact/friction_laws.hpp"
#include "meanfield/coulombian_fit.hpp"

namespace granrheo::apps {

/// Rows "mu_p, I, mu, phi[, mu_err, phi_err]" grouped into runs by mu_p (in order of first
/// appearance). Throws InputError naming the file and line for anything malformed or empty.
std::vector<meanfield::RheologyRun> read_rheology_runs(const std::string& path);

/// Writes runs in the format read_rheology_runs reads (atomically).
void write_rheology_runs(const std::string& path, const std::vector<meanfield::RheologyRun>& runs);

/// Rows "Fn [N], mu_p" of a friction table.
contact::TableFriction read_friction_table(const std::string& path);

}  // namespace granrheo::apps
