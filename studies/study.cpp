#include "studies/study.hpp"

#include <algorithm>
#include <cmath>
#include <csignal>
#include <filesystem>

#include "core/errors.hpp"

using nlohmann::json;

namespace dca::studies {
namespace {

json finite(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

// What --plan shows: which runs are stored and how the others would run.
void survey(StudyOutcome& out, db::Store& store, const StudyOptions& opt) {
  const Plan& plan = out.plan;
  out.stored = stored_runs(plan, store);
  std::size_t n_stored = 0, particles = 0;
  for (std::size_t k = 0; k < plan.runs.size(); ++k) {
    n_stored += out.stored[k];
    if (!out.stored[k]) particles = std::max(particles, particle_count(plan.runs[k].scene));
  }
  out.would_run = choose_parallelism(plan.runs.size() - n_stored, default_cores(), opt.jobs,
                                     opt.threads, particles);
  // A stored run is predicted at the threads it ran with, so that the two compare.
  CostModel model;
  for (std::size_t k = 0; k < plan.runs.size(); ++k) {
    const auto r = out.stored[k] ? store.find_run(plan.runs[k].hash) : std::nullopt;
    const int threads = r && r->threads > 0 ? r->threads : out.would_run.threads;
    out.cost.push_back(model.estimate(plan.runs[k].scene, threads));
    out.measured.emplace_back(r ? static_cast<double>(r->steps) : 0.0, r ? r->wall_s : 0.0);
  }
}

json plan_json(const StudyOutcome& o) {
  const Plan& plan = o.plan;
  json runs = json::array();
  std::size_t n_stored = 0;
  for (std::size_t k = 0; k < plan.runs.size(); ++k) {
    n_stored += o.stored[k];
    const RunCost& c = o.cost[k];
    json run = {{"index", k + 1},
                {"hash", plan.runs[k].hash},
                {"stored", static_cast<bool>(o.stored[k])},
                {"point", plan.runs[k].point},
                {"predicted",
                 {{"t_end", c.t_end},
                  {"steady_stop", c.steady_stop},
                  {"t_stop", c.t_stop},
                  {"dt", c.dt},
                  {"steps", c.steps},
                  {"steps_max", c.steps_max},
                  {"wall_s", c.wall_s},
                  {"wall_max_s", c.wall_max_s}}}};
    if (!c.error.empty()) run["predicted"] = {{"error", c.error}};
    if (o.stored[k])
      run["measured"] = {{"steps", o.measured[k].first}, {"wall_s", o.measured[k].second}};
    runs.push_back(run);
  }
  json j = {{"study", plan.spec.name},
            {"type", to_string(plan.spec.type)},
            {"scene", plan.spec.scene_path},
            {"planned", plan.runs.size()},
            {"stored", n_stored},
            {"to_run", plan.runs.size() - n_stored},
            {"jobs", o.would_run.jobs},
            {"threads_per_run", o.would_run.threads},
            {"parallel", o.would_run.how},
            {"calibrations", plan.calibrations},
            {"predicted_wall_s", predicted_wall_s(o)},
            {"predicted_wall_max_s", predicted_wall_s(o, true)},
            {"runs", runs}};
  if (!plan.spec.cost.empty()) j["cost"] = plan.spec.cost;
  return j;
}

}  // namespace

std::string signal_name(int signal) {
  switch (signal) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    case -1:
      return "request";
  }
  return "signal " + std::to_string(signal);
}

namespace {

json report_json(const StudyOutcome& o, const std::string& db_path) {
  const Plan& plan = o.plan;
  const StudyReport& rep = o.report;
  json runs = json::array();
  for (std::size_t k = 0; k < plan.runs.size(); ++k) {
    const auto& r = rep.outcomes[k];
    json summary = json::object();
    for (const auto& [key, v] : r.result.summary) summary[key] = finite(v);
    json rj = {
        {"index", k + 1},
        {"hash", plan.runs[k].hash},
        {"run_id", r.run_id},
        {"status", to_string(r.status)},
        {"termination", ended(r.status) ? json(core::to_string(r.result.reason)) : json(nullptr)},
        {"point", plan.runs[k].point},
        {"wall_s", r.result.wall_s},
        {"summary", summary}};
    if (!r.error.empty()) rj["error"] = r.error;
    runs.push_back(rj);
  }
  json j = {{"study", plan.spec.name},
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
            {"unstable", o.unstable},
            {"reused_other_build", rep.reused_other_build},
            {"calibrations", plan.calibrations},
            {"predicted_wall_s", predicted_wall_s(o)},
            {"runs", runs}};
  if (!rep.calibration.is_null()) {
    j["calibration"] = rep.calibration;
    j["calibration_id"] = rep.calibration_id;
  }
  if (!rep.calibration_error.empty()) j["calibration_error"] = rep.calibration_error;
  if (rep.interrupted) {
    j["interrupted"] = signal_name(rep.interrupted);
    j["abandoned"] = rep.abandoned;
    j["not_run"] = rep.not_run;
  }
  if (!rep.workers.empty()) {
    json w = json::array();
    for (const auto& x : rep.workers)
      w.push_back({{"rank", x.rank}, {"host", x.host}, {"runs", x.runs_done}, {"lost", x.lost}});
    j["workers"] = w;
  }
  return j;
}

}  // namespace

StudyOutcome run_study(const StudySpec& spec, db::Store& store, const StudyOptions& opt,
                       const StudyProgressFn& progress) {
  StudyOutcome out;
  out.plan = plan_study(spec, &store);
  out.plan_only = opt.plan_only;
  if (opt.plan_only) {
    survey(out, store, opt);
    return out;
  }
  RunOptions ro;
  ro.jobs = opt.jobs;
  ro.threads = opt.threads;
  ro.progress = progress;
  ro.remote = opt.remote;
  ro.stop = opt.stop;
  out.report = run_plan(out.plan, store, ro);
  for (const auto& o : out.report.outcomes)
    if (o.run_id && core::is_failure(o.result.reason)) ++out.unstable;
  return out;
}

json to_json(const StudyOutcome& o, const std::string& db_path) {
  return o.plan_only ? plan_json(o) : report_json(o, db_path);
}

bool is_suite(const json& raw) {
  return raw.is_object() && raw.contains("steps");
}

Suite parse_suite(const json& raw, const std::string& path) {
  const std::string label = "study spec '" + path + "'";
  for (auto it = raw.begin(); it != raw.end(); ++it)
    if (it.key() != "name" && it.key() != "description" && it.key() != "cost" &&
        it.key() != "steps")
      throw SpecError(label + ": /" + it.key() +
                      ": unknown key in a suite; known keys: name description cost steps");
  if (!raw["steps"].is_array() || raw["steps"].empty())
    throw SpecError(label + ": /steps: expected a non-empty list of study spec files");
  const auto dir = std::filesystem::path(path).parent_path();
  std::vector<std::string> files;
  for (std::size_t k = 0; k < raw["steps"].size(); ++k) {
    const json& f = raw["steps"][k];
    if (!f.is_string())
      throw SpecError(label + ": /steps/" + std::to_string(k) + ": expected a file name");
    std::filesystem::path p = f.get<std::string>();
    if (p.is_relative()) p = dir / p;
    if (!std::filesystem::exists(p))
      throw SpecError(label + ": /steps/" + std::to_string(k) + ": no file '" + p.string() + "'");
    files.push_back(p.lexically_normal().string());
  }
  Suite s;
  s.name = raw.value("name", path);
  for (const auto& f : files) s.steps.push_back(load_study_spec(f));
  return s;
}

// The runs still to run, spread over the jobs that would run at once (the
// longest run bounds it from below).
double predicted_wall_s(const StudyOutcome& o, bool at_most) {
  double sum = 0, longest = 0;
  for (std::size_t k = 0; k < o.cost.size(); ++k) {
    if (o.stored[k]) continue;
    const double w = at_most ? o.cost[k].wall_max_s : o.cost[k].wall_s;
    sum += w, longest = std::max(longest, w);
  }
  return std::max(longest, sum / std::max(1, o.would_run.jobs));
}

}  // namespace dca::studies
