// Running a planned study against the store: runs already stored (same hash)
// are reused, the rest run (several at once, or one with several threads) and
// each is stored in one transaction as it ends; a calibration study then fits
// its runs and stores the calibration. Progress goes to a callback.
#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/run_result.hpp"
#include "db/store.hpp"
#include "studies/planner.hpp"

namespace dca::studies {

struct StudyProgress {
  std::size_t total = 0, done = 0, reused = 0, ran = 0, failed = 0;
  struct Running {
    std::size_t index;
    double fraction;  // of the run's expected simulated time
  };
  std::vector<Running> running;
  double wall_s = 0, eta_s = -1;  // -1: no estimate yet
};
using StudyProgressFn = std::function<void(const StudyProgress&)>;

struct RunOptions {
  int jobs = 0;     // runs at a time; 0 = choose
  int threads = 0;  // threads per run; 0 = choose
  int cores = 0;    // 0 = the machine's
  StudyProgressFn progress;
  double progress_interval_s = 1.0;
};

enum class RunStatus { reused, ran, failed };
const char* to_string(RunStatus s);

struct RunOutcome {
  RunStatus status = RunStatus::ran;
  std::int64_t run_id = 0;  // 0: not stored (the run threw)
  core::RunResult result;   // for a reused run: its stored record (no samples)
  std::string error;        // why a failed run failed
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
  std::vector<RunOutcome> outcomes;  // in plan order
  nlohmann::json calibration;        // a calibration study's result (null otherwise)
  std::int64_t calibration_id = 0;
  std::string calibration_error;
};

StudyReport run_study(const Plan& plan, db::Store& store, const RunOptions& opt = {});

// Which planned runs the store already holds (for --plan).
std::vector<bool> stored_runs(const Plan& plan, db::Store& store);

}  // namespace dca::studies
