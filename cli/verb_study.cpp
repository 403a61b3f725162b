// dca study SPEC: plan, reuse stored runs, run the rest, store, summarise.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/study_display.hpp"
#include "cli/verbs.hpp"
#include "core/scene_io/scene_json.hpp"
#include "core/version.hpp"
#include "db/store.hpp"
#include "studies/mpi_study.hpp"
#include "studies/planner.hpp"
#include "studies/study_runner.hpp"
#include "studies/study_spec.hpp"

using nlohmann::json;

namespace dca::cli {
namespace {

json finite(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

void ensure_parent(const std::string& path) {
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
}

}  // namespace

json run_study_spec(const studies::StudySpec& spec, const std::string& db_path, bool plan_only,
                    int jobs, const Common& c, bool print, studies::RemoteExecutor* remote) {
  ensure_parent(db_path);
  db::Store store(db_path);
  const studies::Plan plan = studies::plan_study(spec, &store);
  if (plan_only) {
    const auto stored = studies::stored_runs(plan, store);
    json runs = json::array();
    std::size_t n_stored = 0;
    for (std::size_t k = 0; k < plan.runs.size(); ++k) {
      n_stored += stored[k];
      runs.push_back({{"index", k + 1},
                      {"hash", plan.runs[k].hash},
                      {"stored", static_cast<bool>(stored[k])},
                      {"point", plan.runs[k].point}});
    }
    std::size_t particles = 0;
    for (std::size_t k = 0; k < plan.runs.size(); ++k)
      if (!stored[k]) particles = std::max(particles, studies::particle_count(plan.runs[k].scene));
    const auto par =
        studies::choose_parallelism(plan.runs.size() - n_stored, studies::default_cores(), jobs,
                                    static_cast<int>(c.threads), particles);
    json j = {{"study", spec.name},
              {"type", studies::to_string(spec.type)},
              {"scene", spec.scene_path},
              {"planned", plan.runs.size()},
              {"stored", n_stored},
              {"to_run", plan.runs.size() - n_stored},
              {"jobs", par.jobs},
              {"threads_per_run", par.threads},
              {"parallel", par.how},
              {"calibrations", plan.calibrations},
              {"runs", runs}};
    if (!spec.cost.empty()) j["cost"] = spec.cost;
    if (c.json_out || !print) return j;
    std::printf("study %s (%s), scene %s: %zu runs, %zu stored, %zu to run\n", spec.name.c_str(),
                studies::to_string(spec.type), spec.scene_path.c_str(), plan.runs.size(), n_stored,
                plan.runs.size() - n_stored);
    if (!spec.cost.empty()) std::printf("cost: %s\n", spec.cost.c_str());
    std::printf("would run: %s\n", par.how.c_str());
    for (auto it = plan.calibrations.begin(); it != plan.calibrations.end(); ++it)
      std::printf("from the store: %s %s\n", it.key().c_str(), it->dump().c_str());
    std::printf("%5s %-12s %-7s  %s\n", "run", "hash", "stored", "point");
    for (std::size_t k = 0; k < plan.runs.size(); ++k)
      std::printf("%5zu %-12s %-7s  %s\n", k + 1, plan.runs[k].hash.substr(0, 12).c_str(),
                  stored[k] ? "yes" : "no", point_text(plan.runs[k].point).c_str());
    return j;
  }

  studies::RunOptions opt;
  opt.jobs = jobs;
  opt.threads = static_cast<int>(c.threads);
  opt.progress = study_progress(spec.name, !c.quiet);
  opt.remote = remote;
  if (!c.quiet)
    std::fprintf(stderr, "[study %s] %zu runs planned, database %s\n", spec.name.c_str(),
                 plan.runs.size(), db_path.c_str());
  const auto rep = studies::run_study(plan, store, opt);
  if (!c.quiet && isatty(fileno(stderr))) std::fputc('\n', stderr);
  if (!c.quiet)
    std::fprintf(stderr, "[study %s] %s\n", spec.name.c_str(), rep.parallel.how.c_str());

  json runs = json::array();
  std::size_t unstable = 0;  // stored runs (reused or new) that ended unstable
  for (std::size_t k = 0; k < plan.runs.size(); ++k) {
    const auto& o = rep.outcomes[k];
    if (o.run_id && core::is_failure(o.result.reason)) ++unstable;
    json summary = json::object();
    for (const auto& [key, v] : o.result.summary) summary[key] = finite(v);
    json r = {{"index", k + 1},
              {"hash", plan.runs[k].hash},
              {"run_id", o.run_id},
              {"status", studies::to_string(o.status)},
              {"termination", core::to_string(o.result.reason)},
              {"point", plan.runs[k].point},
              {"wall_s", o.result.wall_s},
              {"summary", summary}};
    if (!o.error.empty()) r["error"] = o.error;
    runs.push_back(r);
  }
  json j = {{"study", spec.name},
            {"study_id", rep.study_id},
            {"db", db_path},
            {"planned", rep.planned},
            {"reused", rep.reused},
            {"ran", rep.ran},
            {"failed", rep.failed},
            {"wall_s", rep.wall_s},
            {"jobs", rep.parallel.jobs},
            {"threads_per_run", rep.parallel.threads},
            {"parallel", rep.parallel.how},
            {"unstable", unstable},
            {"reused_other_build", rep.reused_other_build},
            {"calibrations", plan.calibrations},
            {"runs", runs}};
  if (!rep.calibration.is_null()) {
    j["calibration"] = rep.calibration;
    j["calibration_id"] = rep.calibration_id;
  }
  if (!rep.calibration_error.empty()) j["calibration_error"] = rep.calibration_error;
  if (!rep.workers.empty()) {
    json w = json::array();
    for (const auto& x : rep.workers)
      w.push_back({{"rank", x.rank}, {"host", x.host}, {"runs", x.runs_done}, {"lost", x.lost}});
    j["workers"] = w;
  }
  if (c.json_out || !print) return j;

  std::printf("study %s: %zu planned, %zu reused, %zu ran, %zu failed, %.1f s (database %s)\n",
              spec.name.c_str(), rep.planned, rep.reused, rep.ran, rep.failed, rep.wall_s,
              db_path.c_str());
  if (rep.reused_other_build)
    std::printf(
        "%zu reused run(s) were made by another build of dca (runs.git_hash); the run "
        "identity holds the engine version %s, not the commit\n",
        rep.reused_other_build, core::version());
  if (unstable)
    std::printf(
        "%zu stored run(s) ended unstable (a rerun reuses them: the engine is "
        "deterministic; change the scene to retry)\n",
        unstable);
  std::printf("%5s %7s %-7s %-14s %9s  %-44s %s\n", "run", "run_id", "status", "termination",
              "wall [s]", "result", "point");
  for (std::size_t k = 0; k < plan.runs.size(); ++k) {
    const auto& o = rep.outcomes[k];
    std::printf("%5zu %7lld %-7s %-14s %9.1f  %-44s %s\n", k + 1, static_cast<long long>(o.run_id),
                studies::to_string(o.status), core::to_string(o.result.reason), o.result.wall_s,
                (o.error.empty() || o.run_id ? headline(o.result) : o.error).c_str(),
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
  return j;
}

// A suite spec ({"name", "description", "cost", "steps": [spec files]}) runs its
// steps in order into one store, so a later step can use an earlier one's
// calibration.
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
// The study (or suite) itself, on rank 0 or locally.
int study_steps(const std::string& spec_path, const std::string& db_path, bool plan_only, int jobs,
                const Common& c, studies::mpi::Session& mpi,
                std::unique_ptr<studies::RemoteExecutor>& remote) {
  json raw;
  try {
    raw = core::read_json_file(spec_path);
  } catch (const std::exception& e) {
    throw studies::SpecError(std::string("study spec: ") + e.what());
  }
  if (!(raw.is_object() && raw.contains("steps"))) {
    const studies::StudySpec spec = studies::load_study_spec(spec_path);
    const json j = run_study_spec(spec, db_path, plan_only, jobs, c, true, remote.get());
    if (c.json_out) std::cout << j.dump(2) << "\n";
    end_if_lost(mpi, remote);
    if (plan_only) return 0;
    if (j.contains("calibration_error")) return 1;
    return j["failed"].get<std::size_t>() > 0 || j["unstable"].get<std::size_t>() > 0 ? 2 : 0;
  }
  const std::string label = "study spec '" + spec_path + "'";
  for (auto it = raw.begin(); it != raw.end(); ++it)
    if (it.key() != "name" && it.key() != "description" && it.key() != "cost" &&
        it.key() != "steps")
      throw studies::SpecError(label + ": /" + it.key() +
                               ": unknown key in a suite; known keys: name description cost steps");
  if (!raw["steps"].is_array() || raw["steps"].empty())
    throw studies::SpecError(label + ": /steps: expected a non-empty list of study spec files");
  const auto dir = std::filesystem::path(spec_path).parent_path();
  std::vector<std::string> files;
  for (std::size_t k = 0; k < raw["steps"].size(); ++k) {
    const json& f = raw["steps"][k];
    if (!f.is_string())
      throw studies::SpecError(label + ": /steps/" + std::to_string(k) + ": expected a file name");
    std::filesystem::path p = f.get<std::string>();
    if (p.is_relative()) p = dir / p;
    if (!std::filesystem::exists(p))
      throw studies::SpecError(label + ": /steps/" + std::to_string(k) + ": no file '" +
                               p.string() + "'");
    files.push_back(p.lexically_normal().string());
  }
  // Every step's spec is read (and so checked) before anything runs.
  std::vector<studies::StudySpec> specs;
  for (const auto& f : files) specs.push_back(studies::load_study_spec(f));
  const auto t0 = std::chrono::steady_clock::now();
  json steps = json::array();
  std::size_t planned = 0, reused = 0, ran = 0, failed = 0, unstable = 0;
  int rc = 0;
  for (std::size_t k = 0; k < specs.size(); ++k) {
    if (!c.json_out)
      std::printf("%s== step %zu/%zu: %s\n", k ? "\n" : "", k + 1, specs.size(),
                  specs[k].name.c_str());
    std::fflush(stdout);
    json j;
    try {
      j = run_study_spec(specs[k], db_path, plan_only, jobs, c, true, remote.get());
    } catch (const studies::SpecError& e) {
      // A later step may need a calibration an earlier step has not stored yet.
      if (!plan_only || specs[k].use_calibrations.empty()) throw;
      j = {{"study", specs[k].name}, {"planned_after_earlier_steps", e.what()}};
      if (!c.json_out) std::printf("planned once the earlier steps have stored: %s\n", e.what());
    }
    if (j.contains("planned")) planned += j["planned"].get<std::size_t>();
    if (!plan_only) {
      reused += j["reused"].get<std::size_t>();
      ran += j["ran"].get<std::size_t>();
      failed += j["failed"].get<std::size_t>();
      unstable += j["unstable"].get<std::size_t>();
      if (j.contains("calibration_error")) rc = 1;
    }
    steps.push_back(j);
    if (rc) break;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  json out = {{"study", raw.value("name", spec_path)},
              {"db", db_path},
              {"steps", steps},
              {"planned", planned},
              {"wall_s", wall}};
  if (!plan_only)
    out["reused"] = reused, out["ran"] = ran, out["failed"] = failed, out["unstable"] = unstable;
  if (c.json_out)
    std::cout << out.dump(2) << "\n";
  else if (!plan_only)
    std::printf("\nsuite %s: %zu planned, %zu reused, %zu ran, %zu failed, %.1f s\n",
                out["study"].get<std::string>().c_str(), planned, reused, ran, failed, wall);
  end_if_lost(mpi, remote);
  if (rc || plan_only) return rc;
  return failed + unstable > 0 ? 2 : 0;
}

}  // namespace

int cmd_study(const std::string& spec_path, const std::string& db_path, bool plan_only, int jobs,
              double worker_timeout_s, const Common& c) {
  const int launched = studies::mpi::launched_size();
  if (launched > 1 && !studies::mpi::built_with_mpi())
    throw std::invalid_argument(
        "started by mpirun with " + std::to_string(launched) +
        " ranks, but this dca was built without MPI: install libopenmpi-dev and openmpi-bin "
        "(scripts/setup.sh does) and rebuild, or run the study without mpirun");
  // Rank 0 plans, stores and hands out runs; the other ranks only run them.
  studies::mpi::Session mpi;
  if (mpi.distributed() && mpi.rank() != 0) return studies::mpi::serve_runs(mpi);
  if (mpi.distributed() && jobs > 0)
    throw std::invalid_argument("--jobs: not with mpirun; each worker rank runs one run at a time");
  std::unique_ptr<studies::RemoteExecutor> remote;
  if (mpi.distributed())
    remote = studies::mpi::make_dispatcher(mpi, static_cast<int>(c.threads),
                                           studies::mpi::DispatchOptions{worker_timeout_s});
  if (remote && !c.quiet)
    std::fprintf(stderr, "[mpi] %d ranks: rank 0 keeps the store, %d worker rank(s) run\n",
                 mpi.size(), mpi.size() - 1);
  try {
    return study_steps(spec_path, db_path, plan_only, jobs, c, mpi, remote);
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

}  // namespace dca::cli
