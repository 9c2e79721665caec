#pragma once
// `granrheo network RUN.h5 [RUN.h5 ...]`: contact-network analysis of a run's contact
// snapshots (SPEC §5, seed paper Appendix Fig. 5), with mu~_p against the mean-field model.
#include <CLI/CLI.hpp>

namespace granrheo::apps {

void add_network_command(CLI::App& app);

}  // namespace granrheo::apps
