#include "studies/planner.hpp"

#include <map>
#include <sstream>

#include "core/errors.hpp"
#include "core/physics_version.hpp"
#include "core/scene_io/scene_json.hpp"
#include "core/version.hpp"
#include "studies/calibration_json.hpp"
#include "studies/sha256.hpp"

using nlohmann::json;

namespace dca::studies {
namespace {

// The value at a dotted path of a resolved scene, e.g. "material.eta".
const json* value_at(const json& j, const std::string& dotted) {
  const json* node = &j;
  std::stringstream ss(dotted);
  std::string part;
  while (std::getline(ss, part, '.')) {
    if (!node->is_object() || !node->contains(part)) return nullptr;
    node = &(*node)[part];
  }
  return node;
}

double number_param(const json& resolved, const std::string& dotted, const std::string& where) {
  const json* v = value_at(resolved, dotted);
  if (!v || !v->is_number())
    throw SpecError(where + ": '" + dotted + "' is not a number in the resolved scene");
  return v->get<double>();
}

void set_param(json& scene, const std::string& dotted, const json& value) {
  core::apply_override(scene, dotted + "=" + value.dump());
}

// The index of each axis for point k of the product (the last axis fastest).
std::vector<std::size_t> digits(std::size_t k, const std::vector<VaryAxis>& axes) {
  std::vector<std::size_t> d(axes.size());
  for (std::size_t a = axes.size(); a-- > 0;) {
    d[a] = k % axes[a].values.size();
    k /= axes[a].values.size();
  }
  return d;
}

}  // namespace

json canonical_scene(const core::Scene& s) {
  json j = core::scene_to_json(s);
  for (const char* k : {"name", "description", "threads", "output"}) j.erase(k);
  // A block given by size is the block of cells it resolves to: the same
  // particles are the same run whichever way the scene spells them.
  json& blocks = j["geometry"]["blocks"];
  for (std::size_t k = 0; k < s.blocks.size(); ++k) {
    if (!blocks[k].contains("size")) continue;
    blocks[k].erase("size");
    blocks[k]["cells"] = {s.blocks[k].cells[0], s.blocks[k].cells[1]};
  }
  return j;
}

json model_of(const core::Scene& s) {
  const json j = canonical_scene(s);
  json m = {{"resolution", j["resolution"]}, {"kernel", j["kernel"]}};
  if (j["forces"].contains("pair_force")) m["pair_law"] = j["forces"]["pair_force"]["law"];
  return m;
}

std::string run_hash(const core::Scene& s) {
  return sha256_hex("dca physics " + std::to_string(core::kPhysicsVersion) + "\n" +
                    canonical_scene(s).dump());
}

Plan plan_study(const StudySpec& spec, db::Store* store) {
  Plan plan;
  plan.spec = spec;
  const std::string label = "study '" + spec.name + "'";

  json base = spec.scene_json;
  if (!base.is_object()) throw SpecError(label + ": /scene: the scene file holds no JSON object");
  if (!spec.probes.is_null()) base["probes"].merge_patch(spec.probes);
  if (!spec.stop.is_null()) base["stop"].merge_patch(spec.stop);
  if (!spec.time.is_null()) base["time"].merge_patch(spec.time);
  try {
    for (auto it = spec.set.begin(); it != spec.set.end(); ++it) set_param(base, it.key(), *it);
  } catch (const core::SceneError& e) {
    throw SpecError(label + ": /set: " + e.what());
  }

  // Calibrated values replace the scene's own; gamma follows alpha1 per point.
  std::optional<json> st_cal;
  std::vector<std::pair<std::string, json>> models;  // of the calibrations used
  for (const auto& name : spec.use_calibrations) {
    if (!store)
      throw SpecError(label + ": /use_calibrations needs a store (--db FILE) holding calibrations");
    const bool a2 = name.starts_with("alpha2");
    const char* kind = a2 ? "contact_angle" : "surface_tension";
    const std::string geometry = a2 && name.size() > 7 ? name.substr(7) : "";
    const auto rec = geometry.empty() ? store->latest_calibration(kind)
                                      : store->latest_contact_angle_calibration(geometry);
    const std::string where = std::string("the store's latest ") + kind + " calibration" +
                              (geometry.empty() ? "" : " in the " + geometry + " geometry");
    if (!rec)
      throw SpecError(label + ": /use_calibrations: " + where.substr(4) + " is missing: run the " +
                      kind + " study (or dca calibrate --db) first");
    const json r = json::parse(rec->result_json, nullptr, false);
    if (r.is_discarded() || !r.is_object())
      throw SpecError(label + ": /use_calibrations: calibration " + std::to_string(rec->id) +
                      " in the store is not valid JSON");
    if (r.contains("model"))
      models.emplace_back(std::string(kind) + " calibration " + std::to_string(rec->id),
                          r["model"]);
    try {
      if (name == "alpha1") {
        const double a1 = alpha1_from_calibration(r, where);
        set_param(base, "forces.pair_force.alpha1", a1);
        plan.calibrations["alpha1"] = {{"value", a1}, {"calibration_id", rec->id}};
      } else if (a2) {
        const double a2 = alpha2_from_calibration(r, where);
        set_param(base, "forces.pair_force.alpha2", a2);
        plan.calibrations["alpha2"] = {{"value", a2},
                                       {"calibration_id", rec->id},
                                       {"geometry", r.value("geometry", "sessile")}};
        if (r.contains("target_theta"))
          plan.calibrations["theta_s"] = {{"value", r["target_theta"]},
                                          {"calibration_id", rec->id}};
      } else {
        st_cal = r;
        plan.calibrations["gamma"] = {{"calibration_id", rec->id}};
      }
    } catch (const std::invalid_argument& e) {
      throw SpecError(label + ": /use_calibrations: " + e.what());
    }
  }

  std::size_t points = static_cast<std::size_t>(spec.repeats);
  for (const auto& ax : spec.vary) {
    if (points > 100000 / ax.values.size())
      throw SpecError(label + ": the plan has more than 100000 runs");
    points *= ax.values.size();
  }
  points /= static_cast<std::size_t>(spec.repeats);
  for (std::size_t k = 0; k < points; ++k) {
    const auto d = digits(k, spec.vary);
    for (int rep = 0; rep < spec.repeats; ++rep) {
      PlannedRun run;
      run.index = plan.runs.size();
      json j = base;
      std::string where = label + ", run " + std::to_string(run.index + 1);
      try {
        for (std::size_t a = 0; a < spec.vary.size(); ++a)
          if (spec.vary[a].times.empty()) {
            set_param(j, spec.vary[a].param, spec.vary[a].values[d[a]]);
            run.point[core::override_path(base, spec.vary[a].param)] = spec.vary[a].values[d[a]];
          }
        // Products and links read the other parameters' resolved values.
        auto resolved = [&] { return core::scene_to_json(core::parse_scene(j)); };
        for (std::size_t a = 0; a < spec.vary.size(); ++a)
          if (!spec.vary[a].times.empty()) {
            const double f = spec.vary[a].values[d[a]].get<double>();
            const double v = f * number_param(resolved(), spec.vary[a].times, where);
            set_param(j, spec.vary[a].param, v);
            run.point[spec.vary[a].param + "/" + spec.vary[a].times] = f;
            run.point[spec.vary[a].param] = v;
          }
        for (const auto& l : spec.linked) {
          const double v = l.factor * number_param(resolved(), l.from, where);
          set_param(j, l.param, v);
          run.point[l.param] = v;
        }
        if (st_cal) {
          if (!j.contains("probes") || !j["probes"].contains("tube"))
            throw SpecError(
                where + ": /use_calibrations: gamma is for a tube probe's Ca; the scene has none");
          const double a1 = number_param(resolved(), "forces.pair_force.alpha1", where);
          const double g =
              gamma_from_calibration(*st_cal, a1, "the store's surface_tension calibration");
          set_param(j, "probes.tube.gamma", g);
          run.point["probes.tube.gamma"] = g;
        }
        if (spec.repeats > 1) {
          set_param(j, "geometry.seed", rep);
          run.point["repeat"] = rep;
        }
        run.scene = core::parse_scene(j);
      } catch (const core::SceneError& e) {
        throw SpecError(where + " " + run.point.dump() + ": " + e.what());
      } catch (const std::invalid_argument& e) {
        throw SpecError(where + ": " + e.what());
      }
      if (spec.type == StudyType::surface_tension && !run.scene.probe<core::DropletProbeSpec>())
        throw SpecError(
            label + ": /scene: a surface_tension study needs a droplet probe (/probes/droplet)");
      if (spec.type == StudyType::contact_angle && !run.scene.probe<core::SessileProbeSpec>())
        throw SpecError(label +
                        ": /scene: a contact_angle study needs a sessile probe (/probes/sessile)");
      if (spec.type != StudyType::sweep && !run.scene.forces.pair_force)
        throw SpecError(label + ": /scene: a calibration needs a pair_force");
      for (const auto& [what, model] : models)
        if (model != model_of(run.scene))
          throw SpecError(where + ": /use_calibrations: the " + what + " was made with " +
                          model.dump() + ", this scene has " + model_of(run.scene).dump() +
                          ": calibrate at this resolution, kernel and pair law");
      run.hash = run_hash(run.scene);
      plan.runs.push_back(std::move(run));
    }
  }
  if (spec.repeats > 1 && !plan.runs.empty()) {
    if (!(plan.runs.front().scene.jitter > 0))
      throw SpecError(label +
                      ": /repeats: the engine is deterministic, so repeats differ only "
                      "through the initial perturbation: set geometry.jitter > 0 "
                      "(/set) for repeats > 1");
  }
  std::map<std::string, std::size_t> seen;
  for (const auto& r : plan.runs) {
    const auto [it, fresh] = seen.emplace(r.hash, r.index);
    if (!fresh)
      throw SpecError(label + ": runs " + std::to_string(it->second + 1) + " and " +
                      std::to_string(r.index + 1) +
                      " are the same scene (a value repeats in /vary)");
  }
  // The study is this spec with these runs: a changed scene file, engine
  // version or calibration gives a new study row instead of mixing runs.
  std::string ids = spec.source.dump();
  for (const auto& r : plan.runs) ids += "\n" + r.hash;
  plan.spec_hash = sha256_hex(ids);
  return plan;
}

}  // namespace dca::studies
