// Running a planned study against the store: runs already stored (same hash)
// are reused, the rest run (several at once, or one with several threads, or
// on MPI worker ranks) and each is stored in one transaction as it ends; a
// calibration study then fits its runs and stores the calibration. Progress
// goes to a callback. The entry point from a spec is run_study
// (studies/study.hpp); run_plan is its second half.
#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/run_result.hpp"
#include "db/store.hpp"
#include "studies/planner.hpp"
#include "studies/stop_request.hpp"
#include "studies/study_progress.hpp"

namespace dca::studies {

// abandoned: in flight when the study was asked to stop, and stopped (not
// stored); not_run: not started before the stop.
enum class RunStatus { reused, ran, failed, abandoned, not_run };
const char* to_string(RunStatus s);
// Whether the run has a termination to show (it was reused or ran to an end).
inline bool ended(RunStatus s) {
  return s != RunStatus::abandoned && s != RunStatus::not_run;
}

struct RunOutcome {
  RunStatus status = RunStatus::ran;
  std::int64_t run_id = 0;  // 0: not stored (the run threw)
  core::RunResult result;   // for a reused run: its stored record (no samples)
  std::string error;        // why a failed run failed
  // A result to use: reused, or run to its end (a record, stored where there
  // is a store); false for a run that threw.
  bool recorded = false;
};

// One planned run executed in this process, ready to store: its record,
// samples and final particles. No record when the run threw something other
// than a SceneError (then it is not stored, and a rerun tries again); a
// refused scene and an unstable run have one (stored as failed).
struct ExecutedRun {
  RunOutcome outcome;
  std::optional<db::RunRecord> record;
  std::vector<db::SampleRecord> samples;
  std::optional<db::SnapshotRecord> snapshot;
};
// `sim_time` is called with the simulated time now and then (every 0.5 s at
// most), and so is `keep_going`: when it returns false the run is abandoned
// (status abandoned, no record).
ExecutedRun execute_run(const PlannedRun& run, int threads,
                        const std::function<void(double)>& sim_time = {},
                        const std::function<bool()>& keep_going = {});
// The simulated time a run is expected to reach (for its progress fraction).
double expected_sim_time(const core::Scene& s);
// A stored record as the result a fresh run returns (without samples).
core::RunResult result_from_record(const db::RunRecord& r);

// Runs executed elsewhere: on MPI worker ranks (studies/mpi_study.hpp).
class RemoteExecutor {
 public:
  virtual ~RemoteExecutor() = default;
  virtual int workers() const = 0;
  virtual int default_threads() const = 0;
  // Runs handed out and not yet back (non-zero when run_all left by an error).
  virtual std::size_t in_flight() const = 0;
  // Their plan indices.
  virtual std::vector<std::size_t> in_flight_runs() const = 0;
  // Executes the listed runs of the plan. `done` is called on this thread with
  // each run as it ends; `state` with the workers' state now and then. After
  // a stop request no run is handed out, and those out are waited for up to
  // the request's grace time; in_flight() then says how many are still out.
  virtual void run_all(const Plan& plan, const std::vector<std::size_t>& todo, int threads,
                       const std::function<void(std::size_t, ExecutedRun&&)>& done,
                       const std::function<void(const std::vector<WorkerState>&)>& state,
                       const StopRequest* stop = nullptr) = 0;
};

struct RunOptions {
  int jobs = 0;     // runs at a time; 0 = choose
  int threads = 0;  // threads per run; 0 = choose
  int cores = 0;    // 0 = the machine's
  StudyProgressFn progress;
  double progress_interval_s = 1.0;
  RemoteExecutor* remote = nullptr;   // set: the runs execute there, this process stores them
  const StopRequest* stop = nullptr;  // set: watched between runs and within them
};

// The cores a study uses when not told: the processors OpenMP sees.
int default_cores();

struct Parallelism {
  int jobs = 1, threads = 1;
  std::string how;
};
// The rule, by run size: runs smaller than kParallelRunsBelow particles go one
// per core (threads would have little work per step); larger runs go one at a
// time with every core as threads: on this 2-core machine two tube runs took
// the same wall time either way (17.7/16.9 s parallel, 17.5/18.3 s threaded),
// and threads leave no core idle behind the study's last, longest run.
// `particles` is the largest run's particle count.
constexpr std::size_t kParallelRunsBelow = 1000;
Parallelism choose_parallelism(std::size_t runs, int cores, int jobs, int threads,
                               std::size_t particles);
std::size_t particle_count(const core::Scene& s);

struct StudyReport {
  std::string name;
  std::int64_t study_id = 0;
  std::size_t planned = 0, reused = 0, ran = 0, failed = 0;
  std::size_t reused_other_build = 0;  // reused runs made by another git commit
  double wall_s = 0;
  Parallelism parallel;
  std::vector<WorkerState> workers;  // a distributed study's worker ranks at the end
  std::vector<RunOutcome> outcomes;  // in plan order
  nlohmann::json calibration;        // a calibration study's result (null otherwise)
  std::int64_t calibration_id = 0;
  std::string calibration_error;
  // A stop request ended the study early: its signal (-1: a caller's), the
  // runs abandoned in flight and those never started.
  int interrupted = 0;
  std::size_t abandoned = 0, not_run = 0;
};

StudyReport run_plan(const Plan& plan, db::Store& store, const RunOptions& opt = {});
// The same without a store: every run runs and nothing is kept (dca calibrate
// without --db); a calibration plan is fitted all the same.
StudyReport run_plan_unstored(const Plan& plan, const RunOptions& opt = {});

// Which planned runs the store already holds (for --plan).
std::vector<bool> stored_runs(const Plan& plan, db::Store& store);

}  // namespace dca::studies
