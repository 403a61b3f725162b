// What a running study reports through its progress callback (the runs done,
// those running and how far, the worker ranks of a distributed study, an
// ETA), kept apart from the runner so that the calibrations' headers can take
// a progress callback without the store and the planner.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace dca::studies {

// A worker rank of a distributed study (studies/mpi_study.hpp), as progress shows it.
struct WorkerState {
  int rank = 0;
  std::string host;
  long run = -1;  // plan index of the run in flight; -1: idle
  double fraction = 0;
  std::size_t runs_done = 0;
  bool lost = false;  // silent beyond the timeout: its run went back to the queue
};

struct StudyProgress {
  std::size_t total = 0, done = 0, reused = 0, ran = 0, failed = 0;
  struct Running {
    std::size_t index;
    double fraction;  // of the run's expected simulated time
  };
  std::vector<Running> running;
  std::vector<WorkerState> workers;  // distributed studies only
  double wall_s = 0, eta_s = -1;     // -1: no estimate yet
};
using StudyProgressFn = std::function<void(const StudyProgress&)>;

// Seconds a study has left. A running run's rest comes from its own rate once
// it is 5 % done (the runs of one study differ in cost by orders of magnitude,
// so the mean of the finished ones can be far off for the one running), else
// from that mean less its elapsed time; queued runs count at the mean; the
// work is shared over `jobs` and the result is never less than the longest
// running rest. A steady stop can end a run early, so the rate-based part is
// an upper bound. -1 where nothing gives an estimate yet (mean_run_s < 0: no
// run finished).
struct RunningRun {
  double fraction;   // of the run's expected simulated time
  double elapsed_s;  // wall time since it started
};
double estimate_eta(const std::vector<RunningRun>& running, std::size_t queued, double mean_run_s,
                    int jobs);

}  // namespace dca::studies
