// The one way a study runs, for dca study, dca calibrate --db, the
// inversion's refinement and verification sweeps, and the MPI path: the spec
// is planned against the store, the runs the store holds are reused (by
// hash), the rest run here or on the MPI worker ranks, each is stored in one
// transaction as it ends, and a calibration study's calibration is fitted
// and stored. Progress goes to a callback; the callers only print.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "db/store.hpp"
#include "studies/cost_model.hpp"
#include "studies/planner.hpp"
#include "studies/study_progress.hpp"
#include "studies/study_runner.hpp"
#include "studies/study_spec.hpp"

namespace dca::studies {

struct StudyOptions {
  bool plan_only = false;             // plan and say what the store holds; run nothing
  int jobs = 0;                       // runs at a time; 0 = choose
  int threads = 0;                    // threads per run; 0 = choose
  RemoteExecutor* remote = nullptr;   // the MPI dispatcher of a distributed study (rank 0)
  const StopRequest* stop = nullptr;  // a Ctrl-C or SIGTERM: stop early, store what ended
};

struct StudyOutcome {
  Plan plan;
  bool plan_only = false;
  // plan_only: which planned runs the store holds, and how the rest would run.
  std::vector<bool> stored;
  Parallelism would_run;
  // Each planned run's predicted cost at would_run's threads, and for a
  // stored run what it measured (steps, wall_s; 0 where not stored), so that
  // a plan over a store checks its own predictions.
  std::vector<RunCost> cost;
  std::vector<std::pair<double, double>> measured;
  // Otherwise: what was reused and ran.
  StudyReport report;
  std::size_t unstable = 0;  // stored runs (reused or new) that ended unstable
};

// Throws SpecError when the plan cannot be made (see plan_study), and what
// the store throws when it fails; a run's own failure is in the report.
StudyOutcome run_study(const StudySpec& spec, db::Store& store, const StudyOptions& opt = {},
                       const StudyProgressFn& progress = {});

// With plan_only: the predicted wall time of the runs the store does not
// hold, at the jobs and threads the study would use; at_most: with every
// steady stop firing only at the end of the run's travel or time.
double predicted_wall_s(const StudyOutcome& o, bool at_most = false);

// The summary dca study --json prints: planned, reused, ran, failed, each
// run's status and summary, the calibration, and after a stop request
// "interrupted" (the signal's name), abandoned and not_run; `db_path` as the
// user named it.
nlohmann::json to_json(const StudyOutcome& o, const std::string& db_path);

// SIGINT, SIGTERM, or "request" for a caller's stop (-1).
std::string signal_name(int signal);

// A suite spec ({"name", "description", "cost", "steps": [spec files]}) runs
// its steps in order into one store, so that a later step can use an earlier
// one's calibration.
bool is_suite(const nlohmann::json& raw);
struct Suite {
  std::string name;
  std::vector<StudySpec> steps;  // each read, and so checked, before anything runs
};
// Throws SpecError naming the key or step at fault.
Suite parse_suite(const nlohmann::json& raw, const std::string& path);

}  // namespace dca::studies
