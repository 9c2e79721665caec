#include "apps/sweep/work_queue.hpp"

#include <cstdlib>

#include "core/errors.hpp"

#ifdef GRANRHEO_HAVE_MPI
#include <mpi.h>
#endif

namespace granrheo::apps {

namespace {
constexpr int kRequestTag = 11, kReplyTag = 12;
}

bool launched_by_mpirun() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK");
}

int launched_rank() {
  for (const char* name : {"OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK"})
    if (const char* v = std::getenv(name)) return std::atoi(v);
  return 0;
}

bool built_with_mpi() {
#ifdef GRANRHEO_HAVE_MPI
  return true;
#else
  return false;
#endif
}

WorkQueue::WorkQueue() {
  if (!launched_by_mpirun()) return;
#ifdef GRANRHEO_HAVE_MPI
  // Once per process: a figure runs several sweeps (stages), each with its own queue.
  int started = 0;
  MPI_Initialized(&started);
  if (!started) {
    MPI_Init(nullptr, nullptr);
    std::atexit([] { MPI_Finalize(); });
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  mpi_ = true;
#else
  throw InputError("granrheo sweep was started by mpirun but this build has no MPI: install libopenmpi-dev "
                   "(bash setup.sh does) and rebuild, or run with --jobs N / --shard K/N instead");
#endif
}

WorkQueue::~WorkQueue() = default;  // MPI is finalised at exit

std::optional<int> WorkQueue::next() {
  if (rank_ == 0) {
    if (next_ < units_.size()) return units_[next_++];
    return std::nullopt;
  }
#ifdef GRANRHEO_HAVE_MPI
  int request = 0, unit = -1;
  MPI_Send(&request, 1, MPI_INT, 0, kRequestTag, MPI_COMM_WORLD);
  MPI_Recv(&unit, 1, MPI_INT, 0, kReplyTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  if (unit >= 0) return unit;
#endif
  return std::nullopt;
}

void WorkQueue::serve() {
#ifdef GRANRHEO_HAVE_MPI
  if (!mpi_ || rank_ != 0) return;
  for (;;) {
    int waiting = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, kRequestTag, MPI_COMM_WORLD, &waiting, &status);
    if (!waiting) return;
    int request = 0;
    MPI_Recv(&request, 1, MPI_INT, status.MPI_SOURCE, kRequestTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    int unit = next_ < units_.size() ? units_[next_++] : -1;
    if (unit < 0) ++ranks_told_done_;
    MPI_Send(&unit, 1, MPI_INT, status.MPI_SOURCE, kReplyTag, MPI_COMM_WORLD);
  }
#endif
}

void WorkQueue::finish() {
#ifdef GRANRHEO_HAVE_MPI
  if (!mpi_) return;
  if (rank_ == 0) {
    // Each other rank asks until it is told "no more"; it then asks nothing else.
    while (ranks_told_done_ < size_ - 1) {
      int request = 0;
      MPI_Status status;
      MPI_Recv(&request, 1, MPI_INT, MPI_ANY_SOURCE, kRequestTag, MPI_COMM_WORLD, &status);
      int unit = next_ < units_.size() ? units_[next_++] : -1;
      if (unit < 0) ++ranks_told_done_;
      MPI_Send(&unit, 1, MPI_INT, status.MPI_SOURCE, kReplyTag, MPI_COMM_WORLD);
    }
  }
  MPI_Barrier(MPI_COMM_WORLD);
#endif
}

int WorkQueue::broadcast(int value) const {
#ifdef GRANRHEO_HAVE_MPI
  if (mpi_) MPI_Bcast(&value, 1, MPI_INT, 0, MPI_COMM_WORLD);
#endif
  return value;
}

}  // namespace granrheo::apps
