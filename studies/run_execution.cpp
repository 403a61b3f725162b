// One planned run executed in this process, and the record it is stored as
// (studies/study_runner.hpp): shared by the local runner and the MPI workers.
#include "studies/study_runner.hpp"

#include <algorithm>
#include <cmath>
#include <exception>

#include "core/errors.hpp"
#include "core/physics_version.hpp"
#include "core/scene_io/scene_json.hpp"
#include "core/simulation.hpp"
#include "core/version.hpp"

using nlohmann::json;

namespace dca::studies {
namespace {

json finite_or_null(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

core::Termination termination_from(const std::string& s) {
  core::Termination t = core::Termination::time_limit;
  core::termination_from_name(s, t);
  return t;
}

}  // namespace

// A stored run as the result a fresh run would have returned (without samples).
core::RunResult result_from_record(const db::RunRecord& r) {
  core::RunResult res;
  res.reason = termination_from(r.termination);
  res.detail = r.detail;
  res.steps = r.steps;
  res.t = r.t_end;
  res.wall_s = r.wall_s;
  res.particles = static_cast<std::size_t>(r.particles);
  const json s = json::parse(r.summary_json, nullptr, false);
  if (s.is_object())
    for (auto it = s.begin(); it != s.end(); ++it)
      res.summary[it.key()] = it->is_number() ? it->get<double>() : std::nan("");
  const json w = json::parse(r.warnings_json, nullptr, false);
  if (w.is_array())
    for (const auto& x : w)
      if (x.is_string()) res.warnings.push_back(x.get<std::string>());
  return res;
}

namespace {

db::RunRecord record_of(const PlannedRun& p, const core::RunResult& r, int threads,
                        const std::string& started) {
  db::RunRecord rec;
  rec.hash = p.hash;
  rec.scene_name = p.scene.name;
  json scene = core::scene_to_json(p.scene);
  scene.erase("threads");
  rec.scene_json = scene.dump();
  rec.engine_version = core::version();
  rec.physics_version = core::kPhysicsVersion;
  rec.git_hash = core::git_hash();
  rec.build_type = core::build_type();
  rec.threads = threads;
  rec.started = started;
  rec.finished = db::utc_now();
  rec.wall_s = r.wall_s;
  rec.steps = r.steps;
  rec.t_end = r.t;
  rec.particles = static_cast<std::int64_t>(r.particles);
  rec.termination = core::to_string(r.reason);
  rec.detail = r.detail;
  json summary = json::object();
  for (const auto& [k, v] : r.summary) summary[k] = finite_or_null(v);
  rec.summary_json = summary.dump();
  rec.warnings_json = json(r.warnings).dump();
  return rec;
}

// The final state, in particle-id order so that it does not depend on the
// cell sort (and so on the thread count).
db::SnapshotRecord snapshot_of(const core::Particles<2>& p, double t) {
  db::SnapshotRecord s;
  s.t = t;
  const std::size_t n = p.size();
  s.x.resize(n);
  s.y.resize(n);
  s.phase.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t k = p.id[i];
    if (k >= n) continue;  // ids are 0 .. n-1 by construction
    s.x[k] = static_cast<float>(p.x[i][0]);
    s.y[k] = static_cast<float>(p.x[i][1]);
    s.phase[k] = static_cast<std::uint8_t>(p.phase[i]);
  }
  return s;
}

std::vector<db::SampleRecord> samples_of(const core::RunResult& r) {
  std::vector<db::SampleRecord> out;
  out.reserve(r.samples.size());
  for (const auto& s : r.samples) out.push_back({s.t, s.step, s.values});
  return out;
}

// Thrown from the engine's progress callback to leave a run that a stop
// request abandons; never escapes execute_run.
struct RunAbandoned {};

}  // namespace

ExecutedRun execute_run(const PlannedRun& pr, int threads,
                        const std::function<void(double)>& sim_time,
                        const std::function<bool()>& keep_going) {
  ExecutedRun e;
  RunOutcome& o = e.outcome;
  core::Scene scene = pr.scene;
  scene.threads = static_cast<unsigned>(threads);
  const std::string started = db::utc_now();
  try {
    core::Simulation<2> sim(scene);
    o.result = sim.run([&](const core::Progress& p) {
      if (sim_time) sim_time(p.t);
      if (keep_going && !keep_going()) throw RunAbandoned{};
    });
    // The report shows what a reused run would show: the stored summary.
    o.result.summary["neighbours_mean"] = o.result.neighbours_mean;
    if (const auto* tube = pr.scene.probe<core::TubeProbeSpec>())
      o.result.summary["gamma"] = tube->gamma;
    e.record = record_of(pr, o.result, threads, started);
    e.samples = samples_of(o.result);
    e.snapshot = snapshot_of(sim.particles(), o.result.t);
    o.status = core::is_failure(o.result.reason) ? RunStatus::failed : RunStatus::ran;
    if (o.status == RunStatus::failed) o.error = e.record->termination + ": " + o.result.detail;
    // Stored; the report keeps the summary. Freed, not cleared: a study of
    // many runs holds every outcome to its end.
    std::vector<core::Sample>().swap(o.result.samples);
  } catch (const RunAbandoned&) {
    o = RunOutcome{};
    o.status = RunStatus::abandoned;
    o.error = "abandoned: the study was asked to stop";
    e.record.reset();
  } catch (const core::SceneError& ex) {
    // Deterministic: the same scene is refused again, so it is stored as a
    // failed run (a resume reuses it instead of retrying forever).
    o.status = RunStatus::failed;
    o.error = ex.what();
    o.result = core::RunResult{};
    o.result.reason = core::Termination::refused;
    o.result.detail = ex.what();
    e.record = record_of(pr, o.result, threads, started);
    e.samples.clear();
    e.snapshot.reset();
  } catch (const std::exception& ex) {
    // Not stored: a rerun tries again.
    o.status = RunStatus::failed;
    o.error = ex.what();
    e.record.reset();
  }
  return e;
}

// A substrate run ends when the substrate has travelled; otherwise t_max (a
// steady stop comes earlier).
double expected_sim_time(const core::Scene& s) {
  return s.substrate ? std::min(s.time.t_max, s.substrate->end_time()) : s.time.t_max;
}

}  // namespace dca::studies
