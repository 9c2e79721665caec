// granrheo: command-line entry point. Subcommands register themselves on the CLI.
#include <malloc.h>

#include <CLI/CLI.hpp>
#include <iostream>

#include "apps/accuracy/accuracy_command.hpp"
#include "apps/bench/bench_command.hpp"
#include "apps/bench/rigid_bench.hpp"
#include "apps/figures/figure_command.hpp"
#include "apps/meanfield/meanfield_command.hpp"
#include "apps/network/network_command.hpp"
#include "apps/run/export_lammps.hpp"
#include "apps/run/run_command.hpp"
#include "apps/sweep/sweep_command.hpp"
#include "core/errors.hpp"

int main(int argc, char** argv) {
  // Arrays of 1 MiB and more (particle state, neighbour lists, contact history) get their own
  // mappings, so that a buffer outgrown or freed goes back to the system at once instead of
  // staying resident in the heap (the dynamic threshold would let blocks up to 32 MiB stay).
  mallopt(M_MMAP_THRESHOLD, 1 << 20);
  CLI::App app{"granrheo: rheology of dry granular materials with force-dependent friction"};
  app.require_subcommand(1);
  granrheo::apps::add_bench_command(app);
  granrheo::apps::add_rigid_bench_command(app);
  granrheo::apps::add_meanfield_command(app);
  granrheo::apps::add_run_command(app);
  granrheo::apps::add_export_lammps_command(app);
  granrheo::apps::add_network_command(app);
  granrheo::apps::add_sweep_command(app);
  granrheo::apps::add_figure_command(app);
  granrheo::apps::add_accuracy_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const granrheo::InputError& e) {
    std::cerr << "granrheo: input error: " << e.what() << "\n";
    return 2;
  } catch (const granrheo::SimulationError& e) {
    std::cerr << "granrheo: simulation stopped: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
