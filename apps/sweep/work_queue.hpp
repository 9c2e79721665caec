#pragma once
// Hands out the sweep's work units, each exactly once, to the workers of this process and,
// under mpirun, of every rank: rank 0 holds the counter and answers the others' requests
// between its own points, so every rank computes and units are pulled as ranks free up.
// Without MPI (or outside mpirun) it is a plain counter.
#include <optional>
#include <vector>

namespace granrheo::apps {

class WorkQueue {
 public:
  /// Starts MPI (once per process, finalised at exit) when this process was started by
  /// mpirun (OpenMPI or a PMI launcher).
  WorkQueue();
  ~WorkQueue();
  WorkQueue(const WorkQueue&) = delete;
  WorkQueue& operator=(const WorkQueue&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }

  /// Rank 0: the units to hand out, in order (other ranks ignore it).
  void set_units(std::vector<int> units) { units_ = std::move(units); }
  /// The next unit for this rank, or nothing when all are handed out (blocks on ranks > 0).
  std::optional<int> next();
  /// Rank 0: answers the requests that are waiting; call it often while points run.
  void serve();
  /// Every rank once it wants no more units: rank 0 answers until every rank is told there is
  /// no more; then all wait for each other.
  void finish();
  /// Broadcasts an integer from rank 0 (e.g. whether the sweep may start).
  int broadcast(int value) const;

 private:
  int rank_ = 0, size_ = 1;
  bool mpi_ = false;
  std::vector<int> units_;
  std::size_t next_ = 0;
  int ranks_told_done_ = 0;
};

/// Whether this process runs under mpirun (MPI is then started by WorkQueue).
bool launched_by_mpirun();
/// This process's rank as mpirun's environment says (0 outside mpirun).
int launched_rank();
/// Whether this build has MPI support.
bool built_with_mpi();

}  // namespace granrheo::apps
