// dca study SPEC: a study (or suite of studies) through studies::run_study,
// locally or as rank 0 of an MPI job; prints the plan or the summary.
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <vector>

#include "cli/study_display.hpp"
#include "cli/verbs.hpp"
#include "core/scene_io/scene_json.hpp"
#include "core/version.hpp"
#include "db/store.hpp"
#include "studies/mpi_study.hpp"
#include "studies/study.hpp"

using nlohmann::json;

namespace dca::cli {
namespace {

// The first SIGINT or SIGTERM asks the study to stop (studies/stop_request.hpp);
// a second SIGINT ends the process at once, which leaves the store whole
// (each run is one transaction), as a kill does.
studies::StopRequest g_stop;
char g_stop_message[256];  // written before the handlers are installed

extern "C" void on_stop_signal(int sig) {
  if (g_stop.requested()) {
    if (sig == SIGINT) {
      std::signal(SIGINT, SIG_DFL);
      std::raise(SIGINT);
    }
    return;
  }
  g_stop.request(sig);
  [[maybe_unused]] const auto n = write(STDERR_FILENO, g_stop_message, std::strlen(g_stop_message));
}

// SIGINT and SIGTERM ask g_stop while a study runs; the previous actions
// come back after it.
class StopSignals {
 public:
  explicit StopSignals(double grace_s) {
    g_stop.grace_s = grace_s;
    std::snprintf(g_stop_message, sizeof g_stop_message,
                  "\ndca: stopping: no new runs; a run in flight finishes if it will within %g s "
                  "(--grace), else it is abandoned (Ctrl-C again: stop at once)\n",
                  grace_s);
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

void print_plan(const studies::StudyOutcome& o) {
  const auto& plan = o.plan;
  const auto& spec = plan.spec;
  std::size_t n_stored = 0;
  for (bool s : o.stored) n_stored += s;
  std::printf("study %s (%s), scene %s: %zu runs, %zu stored, %zu to run\n", spec.name.c_str(),
              studies::to_string(spec.type), spec.scene_path.c_str(), plan.runs.size(), n_stored,
              plan.runs.size() - n_stored);
  if (!spec.cost.empty()) std::printf("cost: %s\n", spec.cost.c_str());
  std::printf("would run: %s\n", o.would_run.how.c_str());
  for (auto it = plan.calibrations.begin(); it != plan.calibrations.end(); ++it)
    std::printf("from the store: %s %s\n", it.key().c_str(), it->dump().c_str());
  std::printf("%5s %-12s %-7s %10s %9s %10s %9s  %s\n", "run", "hash", "stored", "pred steps",
              "pred [s]", "steps", "wall [s]", "point");
  // Predicted / measured, apart for the runs a steady stop may end (their
  // expected stop is the earliest the rule can fire).
  std::vector<double> steps_ratio, wall_ratio, steady_ratio;
  bool bound = false;  // a steady stop may end a run still to run later than expected
  for (std::size_t k = 0; k < plan.runs.size(); ++k) {
    const auto& c = o.cost[k];
    bound |= !o.stored[k] && c.steady_stop && c.steps_max > c.steps;
    const auto [steps, wall] = o.measured[k];
    char meas[32] = "", pred_steps[24];
    if (o.stored[k]) std::snprintf(meas, sizeof meas, "%10.0f %9.1f", steps, wall);
    std::snprintf(pred_steps, sizeof pred_steps, "%s%.0f", c.steady_stop ? "~" : "", c.steps);
    if (!c.error.empty()) std::snprintf(pred_steps, sizeof pred_steps, "?");
    std::printf("%5zu %-12s %-7s %10s %9.1f %20s  %s\n", k + 1,
                plan.runs[k].hash.substr(0, 12).c_str(), o.stored[k] ? "yes" : "no", pred_steps,
                c.wall_s, meas, point_text(plan.runs[k].point).c_str());
    if (!o.stored[k] || steps <= 0 || wall <= 0 || !c.error.empty()) continue;
    if (c.steady_stop)
      steady_ratio.push_back(c.steps / steps);
    else
      steps_ratio.push_back(c.steps / steps), wall_ratio.push_back(c.wall_s / wall);
  }
  std::printf("predicted: %.0f s for the %zu run(s) to run", studies::predicted_wall_s(o),
              plan.runs.size() - n_stored);
  if (bound)
    std::printf(" (~: a steady stop at the earliest it can fire; at most %.0f s)",
                studies::predicted_wall_s(o, true));
  std::printf("\n");
  for (std::size_t k = 0; k < plan.runs.size(); ++k)
    if (!o.cost[k].error.empty())
      std::printf("run %zu: no estimate: %s\n", k + 1, o.cost[k].error.c_str());
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  if (!steps_ratio.empty()) {
    const auto [slo, shi] = std::minmax_element(steps_ratio.begin(), steps_ratio.end());
    const auto [wlo, whi] = std::minmax_element(wall_ratio.begin(), wall_ratio.end());
    std::printf(
        "predicted / measured over %zu stored run(s): steps %.2f (%.2f-%.2f), wall %.2f "
        "(%.2f-%.2f; stored wall times are those of their machine and load)\n",
        steps_ratio.size(), median(steps_ratio), *slo, *shi, median(wall_ratio), *wlo, *whi);
  }
  if (!steady_ratio.empty()) {
    const auto [lo, hi] = std::minmax_element(steady_ratio.begin(), steady_ratio.end());
    std::printf("predicted / measured over %zu stored steady-stop run(s): steps %.2f (%.2f-%.2f)\n",
                steady_ratio.size(), median(steady_ratio), *lo, *hi);
  }
}

void print_report(const studies::StudyOutcome& o, const std::string& db_path) {
  const auto& plan = o.plan;
  const auto& rep = o.report;
  std::printf("study %s: %zu planned, %zu reused, %zu ran, %zu failed, %.1f s (database %s)\n",
              plan.spec.name.c_str(), rep.planned, rep.reused, rep.ran, rep.failed, rep.wall_s,
              db_path.c_str());
  if (rep.reused_other_build)
    std::printf(
        "%zu reused run(s) were made by another build of dca (runs.git_hash); the run "
        "identity holds the engine version %s, not the commit\n",
        rep.reused_other_build, core::version());
  if (o.unstable)
    std::printf(
        "%zu stored run(s) ended unstable (a rerun reuses them: the engine is "
        "deterministic; change the scene to retry)\n",
        o.unstable);
  std::printf("%5s %7s %-9s %-14s %9s  %-44s %s\n", "run", "run_id", "status", "termination",
              "wall [s]", "result", "point");
  for (std::size_t k = 0; k < plan.runs.size(); ++k) {
    const auto& r = rep.outcomes[k];
    std::printf("%5zu %7lld %-9s %-14s %9.1f  %-44s %s\n", k + 1, static_cast<long long>(r.run_id),
                studies::to_string(r.status),
                studies::ended(r.status) ? core::to_string(r.result.reason) : "-", r.result.wall_s,
                (r.error.empty() || r.run_id ? headline(r.result) : r.error).c_str(),
                point_text(plan.runs[k].point).c_str());
  }
  if (!rep.workers.empty()) {
    std::printf("worker ranks:");
    for (const auto& w : rep.workers)
      std::printf(" %d (%s) %zu run(s)%s", w.rank, w.host.c_str(), w.runs_done,
                  w.lost ? " LOST" : "");
    std::printf("\n");
  }
  if (!rep.calibration_error.empty())
    std::printf("calibration: %s\n", rep.calibration_error.c_str());
}

// One study through studies::run_study: its summary JSON, and its table
// unless --json.
json study_step(const studies::StudySpec& spec, db::Store& store, const std::string& db_path,
                bool plan_only, int jobs, const Common& c, studies::RemoteExecutor* remote) {
  studies::StudyOptions opt;
  opt.plan_only = plan_only;
  opt.jobs = jobs;
  opt.threads = static_cast<int>(c.threads);
  opt.remote = remote;
  opt.stop = &g_stop;
  const auto out =
      studies::run_study(spec, store, opt, study_progress(spec.name, !c.quiet, db_path));
  if (!plan_only) study_finished(out, !c.quiet);
  if (!c.json_out) plan_only ? print_plan(out) : print_report(out, db_path);
  return studies::to_json(out, db_path);
}

}  // namespace

namespace {

// After a lost worker rank every run is stored and the summary printed; the
// live workers are told to stop, and the job ends with exit code 3 (MPI
// cannot finalize with a dead rank).
void end_if_lost(studies::mpi::Session& mpi, std::unique_ptr<studies::RemoteExecutor>& remote) {
  if (!studies::mpi::Session::lost_workers()) return;
  remote.reset();
  std::fprintf(stderr,
               "[mpi] a worker rank was lost; its run went to another worker and every run "
               "is stored. Ending the job (exit code 3): MPI cannot finalize with a dead rank\n");
  mpi.abort_job(3);
}

struct StudyArgs {
  std::string spec, db = "dca.db";
  bool plan_only = false;
  int jobs = 0;
  double worker_timeout = 600;
  double grace = 5;
  int ranks = 1;  // under mpirun: the job's size, for the resume hint
};

// The exit code: 1 for a calibration that could not be fitted, 2 for failed
// or unstable runs.
int study_rc(const StudyArgs& a, const json& j) {
  if (a.plan_only) return 0;
  if (j.contains("calibration_error")) return 1;
  return j["failed"].get<std::size_t>() > 0 || j["unstable"].get<std::size_t>() > 0 ? 2 : 0;
}

// A shell word as typed: quoted when it holds anything but safe characters.
std::string shell_word(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                        "0123456789_-+=/.,:@%") == std::string::npos)
    return s;
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

// After a stop request: what the store holds of the study and the command
// that resumes it (the same one); the exit status 128 + the signal (130 for
// SIGINT, 143 for SIGTERM), as a shell reports a process the signal ended.
int stopped(const StudyArgs& a, const Common& c, const json& j) {
  std::size_t planned = 0, stored = 0, abandoned = 0, not_run = 0;
  auto add = [&](const json& s) {
    planned += s.value("planned", std::size_t{0});
    abandoned += s.value("abandoned", std::size_t{0});
    not_run += s.value("not_run", std::size_t{0});
    if (s.contains("runs"))
      for (const auto& r : s["runs"]) stored += r.value("run_id", std::int64_t{0}) != 0;
  };
  if (j.contains("steps"))
    for (const auto& s : j["steps"]) add(s);
  else
    add(j);
  std::string resume = "dca study " + shell_word(a.spec) + " --db " + shell_word(a.db);
  if (a.ranks > 1) resume = "mpirun -n " + std::to_string(a.ranks) + " " + resume;
  if (a.jobs) resume += " --jobs " + std::to_string(a.jobs);
  if (c.threads) resume += " --threads " + std::to_string(c.threads);
  std::fprintf(stderr,
               "dca: interrupted by %s: %zu of %zu planned run(s) are stored, %zu abandoned in "
               "flight, %zu not started%s. Resume (stored runs are reused):\n  %s\n",
               studies::signal_name(g_stop.signal()).c_str(), stored, planned, abandoned, not_run,
               j.contains("steps") ? " (in the suite's steps begun)" : "", resume.c_str());
  return 128 + g_stop.signal();
}

// A suite's steps in order into one store, and their sums.
int run_suite(const studies::Suite& suite, const StudyArgs& a, const Common& c,
              studies::RemoteExecutor* remote) {
  db::Store store = open_store(a.db);
  const auto t0 = std::chrono::steady_clock::now();
  json steps = json::array();
  std::size_t planned = 0, reused = 0, ran = 0, failed = 0, unstable = 0;
  int rc = 0;
  for (std::size_t k = 0; k < suite.steps.size(); ++k) {
    const auto& spec = suite.steps[k];
    if (!c.json_out)
      std::printf("%s== step %zu/%zu: %s\n", k ? "\n" : "", k + 1, suite.steps.size(),
                  spec.name.c_str());
    std::fflush(stdout);
    json j;
    try {
      j = study_step(spec, store, a.db, a.plan_only, a.jobs, c, remote);
    } catch (const studies::SpecError& e) {
      // A later step may need a calibration an earlier step has not stored yet.
      if (!a.plan_only || spec.use_calibrations.empty()) throw;
      j = {{"study", spec.name}, {"planned_after_earlier_steps", e.what()}};
      if (!c.json_out) std::printf("planned once the earlier steps have stored: %s\n", e.what());
    }
    if (j.contains("planned")) planned += j["planned"].get<std::size_t>();
    if (!a.plan_only) {
      reused += j["reused"].get<std::size_t>();
      ran += j["ran"].get<std::size_t>();
      failed += j["failed"].get<std::size_t>();
      unstable += j["unstable"].get<std::size_t>();
      if (j.contains("calibration_error")) rc = 1;
    }
    steps.push_back(j);
    if (rc || g_stop.requested()) break;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  json out = {{"study", suite.name},
              {"db", a.db},
              {"steps", steps},
              {"planned", planned},
              {"wall_s", wall}};
  if (!a.plan_only)
    out["reused"] = reused, out["ran"] = ran, out["failed"] = failed, out["unstable"] = unstable;
  if (g_stop.requested()) out["interrupted"] = studies::signal_name(g_stop.signal());
  if (c.json_out)
    std::cout << out.dump(2) << "\n";
  else if (!a.plan_only)
    std::printf("\nsuite %s: %zu planned, %zu reused, %zu ran, %zu failed, %.1f s\n",
                suite.name.c_str(), planned, reused, ran, failed, wall);
  if (g_stop.requested() && !a.plan_only) return stopped(a, c, out);
  if (rc || a.plan_only) return rc;
  return failed + unstable > 0 ? 2 : 0;
}

// The study (or suite) itself, on rank 0 or locally.
int study_or_suite(const StudyArgs& a, const Common& c, studies::mpi::Session& mpi,
                   std::unique_ptr<studies::RemoteExecutor>& remote) {
  json raw;
  try {
    raw = core::read_json_file(a.spec);
  } catch (const std::exception& e) {
    throw studies::SpecError(std::string("study spec: ") + e.what());
  }
  int rc = 0;
  if (studies::is_suite(raw)) {
    rc = run_suite(studies::parse_suite(raw, a.spec), a, c, remote.get());
  } else {
    const studies::StudySpec spec = studies::load_study_spec(a.spec);
    db::Store store = open_store(a.db);
    const json j = study_step(spec, store, a.db, a.plan_only, a.jobs, c, remote.get());
    if (c.json_out) std::cout << j.dump(2) << "\n";
    rc = g_stop.requested() && !a.plan_only ? stopped(a, c, j) : study_rc(a, j);
  }
  end_if_lost(mpi, remote);
  // Stopped with runs still on worker ranks: they would block sending their
  // results to a rank 0 that no longer listens, and MPI could not finalize.
  if (g_stop.requested() && remote && remote->in_flight() > 0) {
    std::fprintf(stderr,
                 "[mpi] %zu run(s) still on worker ranks after --grace: ending the job (they "
                 "run again on resume)\n",
                 remote->in_flight());
    remote.reset();
    mpi.abort_job(rc);
  }
  return rc;
}

int cmd_study(StudyArgs a, const Common& c) {
  const int launched = studies::mpi::launched_size();
  if (launched > 1 && !studies::mpi::built_with_mpi())
    throw std::invalid_argument(
        "started by mpirun with " + std::to_string(launched) +
        " ranks, but this dca was built without MPI: install libopenmpi-dev and openmpi-bin "
        "(scripts/setup.sh does) and rebuild, or run the study without mpirun");
  // Rank 0 plans, stores and hands out runs; the other ranks only run them.
  studies::mpi::Session mpi;
  if (mpi.distributed() && mpi.rank() != 0) return studies::mpi::serve_runs(mpi);
  a.ranks = mpi.size();
  if (mpi.distributed() && a.jobs > 0)
    throw std::invalid_argument("--jobs: not with mpirun; each worker rank runs one run at a time");
  std::unique_ptr<studies::RemoteExecutor> remote;
  if (mpi.distributed())
    remote = studies::mpi::make_dispatcher(mpi, static_cast<int>(c.threads),
                                           studies::mpi::DispatchOptions{a.worker_timeout});
  if (remote && !c.quiet)
    std::fprintf(stderr, "[mpi] %d ranks: rank 0 keeps the store, %d worker rank(s) run\n",
                 mpi.size(), mpi.size() - 1);
  const StopSignals stop_signals(a.grace);
  try {
    return study_or_suite(a, c, mpi, remote);
  } catch (const std::exception& e) {
    // A worker still in a run would block sending its result to a rank 0 that
    // no longer listens, and MPI_Finalize would wait for it: end the job.
    if (remote && remote->in_flight() > 0) {
      std::fprintf(stderr,
                   "dca: error: %s\n[mpi] rank 0 stops with %zu run(s) in flight; ending the job "
                   "(stored runs stay: rerun the same command)\n",
                   e.what(), remote->in_flight());
      mpi.abort_job(1);
    }
    throw;
  }
}

}  // namespace

Verb add_study(CLI::App& app, Common& c) {
  auto a = std::make_shared<StudyArgs>();
  auto* study = app.add_subcommand(
      "study", "plan and run a study spec: reuse stored runs, run the rest, store everything");
  study->add_option("spec", a->spec, "study spec JSON (e.g. studies/presets/quick.json)")
      ->required()
      ->check(CLI::ExistingFile);
  study->add_option("--db", a->db, "SQLite store (created if absent)")->capture_default_str();
  study->add_option("--jobs", a->jobs, "runs at a time (0 = one per core while runs remain)")
      ->check(CLI::Range(0, 256));
  study->add_flag("--plan", a->plan_only,
                  "list the planned runs and whether each is stored; run nothing");
  study
      ->add_option("--worker-timeout", a->worker_timeout,
                   "under mpirun --enable-recovery: seconds of silence after which a worker "
                   "rank is lost and its run goes to another")
      ->check(CLI::Range(1.0, 1e7))
      ->capture_default_str();
  study
      ->add_option("--grace", a->grace,
                   "after Ctrl-C or SIGTERM: seconds a run in flight may still take to finish "
                   "and be stored (else it is abandoned and runs on resume)")
      ->check(CLI::Range(0.0, 1e6))
      ->capture_default_str();
  add_common(study, c);
  return {study, [a, &c] { return cmd_study(*a, c); }};
}

}  // namespace dca::cli
