// Distributed studies on MPI: `mpirun -n P dca study SPEC --db FILE`. Rank 0
// owns the plan and the SQLite store and hands runs out one at a time to the
// worker ranks 1 .. P-1 as they become free (runs differ in cost by orders of
// magnitude, so a static split would leave ranks idle); each result is stored
// the moment it arrives, in one transaction, as in a local study. Workers run
// each scene with OpenMP threads and never touch the store.
//
// A worker that dies takes its run in flight with it: with mpirun's default
// (and SLURM's) the whole job ends, every finished run is already stored, and
// the same command resumes the study. Under `mpirun --enable-recovery` rank 0
// goes on: a worker silent for longer than the heartbeat timeout is marked
// lost and its run goes back to the queue for the others.
//
// Built only when CMake finds MPI (DCA_HAVE_MPI); the rest of dca does not
// depend on it.
#pragma once

#include <memory>
#include <string>

#include "studies/study_runner.hpp"

namespace dca::studies::mpi {

// The world size the launcher announces in the environment (Open MPI, MPICH,
// PMIx, SLURM's srun); 1 when dca was started plainly. Needs no MPI library.
int launched_size();
bool built_with_mpi();

// One MPI session for the life of a `dca study` command: MPI_Init on
// construction when launched by mpirun, MPI_Finalize on destruction.
class Session {
 public:
  Session();
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  bool distributed() const { return size_ > 1; }
  // A worker rank was lost (under --enable-recovery). MPI cannot finalize with
  // a dead rank (MPI_Finalize waits for it), so the command ends the job with
  // abort_job once everything is stored and said.
  static bool lost_workers();
  [[noreturn]] void abort_job(int code);

 private:
  int rank_ = 0, size_ = 1;
  bool initialised_ = false;
};

// Rank 0's executor: dispatches runs to the workers. Its destructor tells
// every worker to stop (also when rank 0 leaves with an error).
struct DispatchOptions {
  // A worker that sent nothing (no progress, no result) for this long is lost.
  double heartbeat_timeout_s = 600;
};
std::unique_ptr<RemoteExecutor> make_dispatcher(const Session& s, int threads_per_run,
                                                const DispatchOptions& opt = {});

// A worker rank's life: runs what rank 0 sends until it says stop. Returns the
// process exit code.
int serve_runs(const Session& s);

}  // namespace dca::studies::mpi
