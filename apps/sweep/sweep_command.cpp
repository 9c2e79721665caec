#include "apps/sweep/sweep_command.hpp"

#include <iostream>
#include <memory>

#include "apps/sweep/sweep_index.hpp"
#include "apps/sweep/sweep_runner.hpp"
#include "apps/sweep/sweep_spec.hpp"
#include "core/errors.hpp"

namespace granrheo::apps {
namespace {

struct SweepCommandOptions {
  std::string file;
  std::string out;
  std::string shard;
  bool index_only = false;
  SweepOptions run;
};

void parse_shard(const std::string& text, SweepOptions& o) {
  const auto slash = text.find('/');
  const auto bad = [&] {
    throw InputError("--shard " + text + " is invalid: allowed K/N with integers 1 <= K <= N, e.g. 3/8 "
                     "(Slurm: --shard $((SLURM_ARRAY_TASK_ID+1))/$SLURM_ARRAY_TASK_COUNT)");
  };
  if (slash == std::string::npos) bad();
  try {
    std::size_t a = 0, b = 0;
    o.shard = std::stoi(text.substr(0, slash), &a);
    o.shards = std::stoi(text.substr(slash + 1), &b);
    if (a != slash || b != text.size() - slash - 1) bad();
  } catch (const std::logic_error&) {
    bad();
  }
  if (o.shards < 1 || o.shard < 1 || o.shard > o.shards) bad();
}

int sweep(SweepCommandOptions& o) {
  if (!o.shard.empty()) parse_shard(o.shard, o.run);
  const SweepSpec spec = load_sweep(o.file, o.out);
  if (o.index_only) {
    check_points(spec);
    const IndexCounts c = write_sweep_index(spec);
    std::cout << "index of " << spec.points.size() << " points: " << c.done << " done, " << c.failed
              << " failed, " << c.pending << " not run\n";
    return 0;
  }
  return run_sweep(spec, o.run, std::cout);
}

}  // namespace

void add_sweep_command(CLI::App& app) {
  auto opt = std::make_shared<SweepCommandOptions>();
  CLI::App* cmd = app.add_subcommand("sweep", "Run every point of a sweep file (docs/sweep.md); "
                                              "under mpirun, ranks share the points");
  cmd->add_option("sweep", opt->file, "sweep file (TOML)")->required();
  cmd->add_option("--out", opt->out, "output folder (replaces the file's output)");
  cmd->add_option("--jobs", opt->run.jobs, "points at once (default: all cores, 1 per MPI rank)")
      ->check(CLI::Range(1, 4096));
  cmd->add_option("--threads", opt->run.threads, "OpenMP threads per point (default: cores / jobs)")
      ->check(CLI::Range(1, 4096));
  cmd->add_option("--shard", opt->shard, "run only shard K of N (K/N, 1-based), e.g. one Slurm array task");
  cmd->add_flag("--retry-failed", opt->run.retry_failed, "rerun the points that failed before");
  cmd->add_flag("--estimate", opt->run.estimate_only, "print the points and the estimated cost, run nothing");
  cmd->add_flag("--index-only", opt->index_only, "rebuild the index from the point files (after all shards)");
  cmd->callback([opt]() { throw CLI::RuntimeError(sweep(*opt)); });
}

}  // namespace granrheo::apps
