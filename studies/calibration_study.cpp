#include "studies/calibration_study.hpp"

#include <cmath>
#include <stdexcept>

#include "core/probes/sessile.hpp"
#include "core/probes/tube.hpp"
#include "core/scene_io/scene_json.hpp"
#include "studies/calibration_json.hpp"

using nlohmann::json;

namespace dca::studies {
namespace {

const char* calibrated_param(StudyType type) {
  return type == StudyType::surface_tension ? "forces.pair_force.alpha1"
                                            : "forces.pair_force.alpha2";
}

// The --set overrides as a spec's "set" object (values read as JSON when they parse).
json sets_object(const std::vector<std::string>& sets) {
  json o = json::object();
  for (const auto& s : sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0)
      throw std::invalid_argument("--set '" + s + "' is not of the form key.path=value");
    json v;
    try {
      v = json::parse(s.substr(eq + 1));
    } catch (const json::exception&) {
      v = s.substr(eq + 1);
    }
    o[s.substr(0, eq)] = v;
  }
  return o;
}

RunOptions options_for(const core::Scene& base, const StudyProgressFn& progress) {
  RunOptions opt;
  opt.threads = static_cast<int>(base.threads);
  opt.progress = progress;
  return opt;
}

}  // namespace

Plan calibration_plan(const core::Scene& base, StudyType type, const std::vector<double>& values,
                      std::optional<double> target) {
  Plan plan;
  plan.spec.name = to_string(type);
  plan.spec.type = type;
  plan.spec.target = target;
  for (double v : values) {
    PlannedRun r;
    r.index = plan.runs.size();
    r.scene = base;
    auto& strengths = r.scene.forces.pair_force->strengths;
    (type == StudyType::surface_tension ? strengths.alpha1 : strengths.alpha2) = v;
    r.point[calibrated_param(type)] = v;
    r.hash = run_hash(r.scene);
    plan.runs.push_back(std::move(r));
  }
  return plan;
}

SurfaceTensionResult surface_tension_of(const Plan& plan, const StudyReport& rep) {
  std::vector<SurfaceTensionPoint> pts;
  for (std::size_t k = 0; k < plan.runs.size(); ++k)
    if (rep.outcomes[k].recorded)
      pts.push_back(surface_tension_point(plan.runs[k].scene.forces.pair_force->strengths.alpha1,
                                          rep.outcomes[k].result));
  auto res = fit_surface_tension(plan.runs.front().scene.name, std::move(pts), plan.spec.target);
  res.wall_s = rep.wall_s;
  return res;
}

ContactAngleResult contact_angle_of(const Plan& plan, const StudyReport& rep) {
  std::vector<ContactAnglePoint> pts;
  for (std::size_t k = 0; k < plan.runs.size(); ++k)
    if (rep.outcomes[k].recorded)
      pts.push_back(contact_angle_point(plan.runs[k].scene.forces.pair_force->strengths.alpha2,
                                        rep.outcomes[k].result));
  const auto& s0 = plan.runs.front().scene;
  auto res = fit_contact_angle(s0.name, s0.forces.pair_force->strengths.alpha1, std::move(pts),
                               plan.spec.target);
  res.geometry = contact_angle_geometry(s0);
  res.wall_s = rep.wall_s;
  return res;
}

void finish_calibration(const Plan& plan, db::Store* store, StudyReport& rep) {
  try {
    rep.calibration = plan.spec.type == StudyType::surface_tension
                          ? to_json(surface_tension_of(plan, rep))
                          : to_json(contact_angle_of(plan, rep));
  } catch (const std::exception& e) {
    rep.calibration_error = e.what();
    return;
  }
  rep.calibration["study"] = plan.spec.name;
  rep.calibration["model"] = model_of(plan.runs.front().scene);
  if (!store) return;
  db::ResultRecord r;
  r.study_id = rep.study_id;
  r.kind = to_string(plan.spec.type);
  r.result_json = rep.calibration.dump();
  for (const auto& o : rep.outcomes)
    if (o.recorded) r.run_ids.push_back(o.run_id);
  rep.calibration_id = store->store_calibration(r);
}

SurfaceTensionResult calibrate_surface_tension(const core::Scene& base,
                                               const std::vector<double>& alpha1,
                                               std::optional<double> target_gamma,
                                               const StudyProgressFn& progress) {
  if (alpha1.empty()) throw std::invalid_argument("alpha1: the list is empty");
  for (double a : alpha1)
    if (!(a > 0) || !std::isfinite(a))
      throw std::invalid_argument("alpha1: values must be finite and > 0 J");
  if (!base.forces.pair_force)
    throw std::invalid_argument("the scene has no pair_force to calibrate");
  if (!base.probe<core::DropletProbeSpec>())
    throw std::invalid_argument("the scene has no droplet probe (/probes/droplet)");
  if (target_gamma && !(*target_gamma > 0))
    throw std::invalid_argument("target gamma must be > 0 N/m");
  const Plan plan = calibration_plan(base, StudyType::surface_tension, alpha1, target_gamma);
  return surface_tension_of(plan, run_plan_unstored(plan, options_for(base, progress)));
}

ContactAngleResult calibrate_contact_angle(const core::Scene& base,
                                           const std::vector<double>& alpha2,
                                           std::optional<double> target_theta_deg,
                                           const StudyProgressFn& progress) {
  if (alpha2.empty()) throw std::invalid_argument("alpha2: the list is empty");
  for (double a : alpha2)
    if (!(a >= 0) || !std::isfinite(a))
      throw std::invalid_argument("alpha2: values must be finite and >= 0 J");
  if (!base.forces.pair_force)
    throw std::invalid_argument("the scene has no pair_force to calibrate");
  if (!base.probe<core::SessileProbeSpec>() && !base.probe<core::TubeProbeSpec>())
    throw std::invalid_argument(
        "the scene has no sessile probe (/probes/sessile) and no tube probe (/probes/tube)");
  if (base.probe<core::TubeProbeSpec>() && base.substrate && base.substrate->speed != 0)
    throw std::invalid_argument(
        "a contact-angle calibration in the tube measures its meniscus at rest: set "
        "/substrate/speed to 0");
  if (target_theta_deg && !(*target_theta_deg > 0 && *target_theta_deg < 180))
    throw std::invalid_argument("target theta must be in (0, 180) degrees");
  const Plan plan = calibration_plan(base, StudyType::contact_angle, alpha2, target_theta_deg);
  return contact_angle_of(plan, run_plan_unstored(plan, options_for(base, progress)));
}

core::Scene calibration_scene(const CalibrationRequest& req) {
  core::Scene scene = core::load_scene(req.scene_path, req.sets);
  if (req.threads) scene.threads = static_cast<unsigned>(req.threads);
  // The surface-tension fit names the missing pair force itself.
  if (req.type == StudyType::contact_angle && !scene.forces.pair_force)
    throw std::invalid_argument("the scene has no pair_force");
  return scene;
}

std::optional<db::ResultRecord> alpha1_calibration(db::Store& store) {
  auto cal = store.latest_calibration("surface_tension");
  const json r = cal ? json::parse(cal->result_json, nullptr, false) : json();
  if (r.is_object() && r.contains("target_gamma")) return cal;
  return std::nullopt;
}

StudySpec calibration_spec(const CalibrationRequest& req, db::Store& store) {
  const bool gamma = req.type == StudyType::surface_tension;
  json set = sets_object(req.sets);
  json spec = {
      {"name", to_string(req.type)}, {"type", to_string(req.type)}, {"scene", req.scene_path}};
  if (gamma) {
    spec["vary"] = {
        {{"param", "alpha1"}, {"values", req.values.empty() ? paper_alpha1_values() : req.values}}};
  } else {
    if (req.alpha1)
      set["forces.pair_force.alpha1"] = *req.alpha1;
    else if (alpha1_calibration(store))
      spec["use_calibrations"] = {"alpha1"};
    if (req.values.empty())
      spec["vary"] = {
          {{"param", "alpha2"}, {"values", default_alpha2_fractions()}, {"times", "alpha1"}}};
    else
      spec["vary"] = {{{"param", "alpha2"}, {"values", req.values}}};
  }
  spec["set"] = set;
  if (req.target) spec["target"] = *req.target;
  return parse_study_spec(spec, "", "dca calibrate");
}

json run_calibration(const CalibrationRequest& req, db::Store* store,
                     const StudyProgressFn& progress,
                     const std::function<void(const StudyOutcome&)>& study_done) {
  if (store) {
    StudyOptions opt;
    opt.threads = req.threads;
    const StudyOutcome out = run_study(calibration_spec(req, *store), *store, opt, progress);
    if (study_done) study_done(out);
    const StudyReport& rep = out.report;
    if (!rep.calibration_error.empty()) throw std::runtime_error(rep.calibration_error);
    json cal = rep.calibration;
    cal["calibration_id"] = rep.calibration_id;
    cal["study"] = {{"reused", rep.reused}, {"ran", rep.ran}, {"failed", rep.failed}};
    return cal;
  }
  core::Scene scene = calibration_scene(req);
  if (req.type == StudyType::surface_tension)
    return to_json(calibrate_surface_tension(
        scene, req.values.empty() ? paper_alpha1_values() : req.values, req.target, progress));
  if (req.alpha1) scene.forces.pair_force->strengths.alpha1 = *req.alpha1;
  std::vector<double> alpha2 = req.values;
  if (alpha2.empty())
    for (double f : default_alpha2_fractions())
      alpha2.push_back(f * scene.forces.pair_force->strengths.alpha1);
  return to_json(calibrate_contact_angle(scene, alpha2, req.target, progress));
}

}  // namespace dca::studies
