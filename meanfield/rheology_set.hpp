#pragma once
// A Coulombian rheology with its uncertainty (seed paper Eqs. 4-5, Fig. 4): the laws of
// mu_c, mu_inf, phi_c, phi_m as functions of mu_p with the covariance of each law's
// parameters, the fits at each mu_p they came from, and where the data came from. Read and
// written as a TOML file (docs/meanfield.md, "Rheology files"); the paper's set has the name
// "paper" and is the default of every mean-field command.
#include <string>
#include <vector>

#include "meanfield/coulombian_fit.hpp"

namespace granrheo::meanfield {

struct RheologySet {
  std::string name;    ///< "paper", or e.g. "fig4 quick"
  std::string origin;  ///< where the data came from: the app, preset and cell
  CoulombianRheologyFit laws;             ///< with covariances (none for the paper's)
  std::vector<ConstantFrictionFit> fits;  ///< the fits at each mu_p (none for the paper's)

  CoulombianRheology rheology() const { return laws.rheology(); }
  /// True when some law carries a nonzero covariance (errors can be propagated).
  bool has_covariance() const;
};

/// The paper's fits (Fig. 4 caption), named "paper"; zero covariance: the paper gives none.
RheologySet paper_rheology_set();

/// The file's text (TOML, format "granrheo-rheology" version 1).
std::string rheology_toml(const RheologySet& set);
/// Writes rheology_toml(set) to `path` atomically.
void write_rheology_file(const std::string& path, const RheologySet& set);
/// Reads a file written by write_rheology_file; an InputError naming the file and key for
/// anything missing, malformed or out of range (a covariance that is not symmetric positive
/// semi-definite, a law whose parameters give no finite value on mu_p in [0, 1]).
RheologySet read_rheology_file(const std::string& path);
/// Parses the text of such a file (`source` names it in messages).
RheologySet parse_rheology(const std::string& text, const std::string& source);
/// "paper" (the paper's set) or the path of a rheology file.
RheologySet rheology_set(const std::string& name_or_path);

}  // namespace granrheo::meanfield
