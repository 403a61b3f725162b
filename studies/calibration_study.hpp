// The one calibration path, alpha1 -> gamma (free droplet) and alpha2 ->
// theta_s (sessile droplet): a plan of runs over the calibrated parameter,
// run by the study runner, and the fit of their results. A calibration study
// (a spec of type surface_tension or contact_angle) and dca calibrate with
// --db run it against the store; calibrate_surface_tension and
// calibrate_contact_angle, and dca calibrate without --db, run the same plan
// without one.
#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/scene.hpp"
#include "db/store.hpp"
#include "studies/contact_angle.hpp"
#include "studies/planner.hpp"
#include "studies/study.hpp"
#include "studies/study_runner.hpp"
#include "studies/surface_tension.hpp"

namespace dca::studies {

// The runs of a calibration of `base` over alpha1 (surface_tension) or alpha2
// (contact_angle), in the order given.
Plan calibration_plan(const core::Scene& base, StudyType type, const std::vector<double>& values,
                      std::optional<double> target);

// The fits of a calibration plan's runs that have a result (reused or run to
// their end). Throw std::runtime_error when too few runs measured one.
SurfaceTensionResult surface_tension_of(const Plan& plan, const StudyReport& rep);
ContactAngleResult contact_angle_of(const Plan& plan, const StudyReport& rep);

// The runner's last step for a calibration plan: rep.calibration (or
// rep.calibration_error), stored with its runs where there is a store.
void finish_calibration(const Plan& plan, db::Store* store, StudyReport& rep);

// What dca calibrate asks for.
struct CalibrationRequest {
  StudyType type = StudyType::surface_tension;
  std::string scene_path;
  std::vector<std::string> sets;  // key.path=value overrides
  std::vector<double> values;     // alpha1 or alpha2 (J); empty: the defaults
  // contact_angle: alpha1 (J); unset: the store's surface-tension
  // calibration where it has one with a target, else the scene's.
  std::optional<double> alpha1;
  std::optional<double> target;  // gamma (N/m) or theta_s (deg)
  int threads = 0;               // per run; 0 = choose
};

// The scene a request calibrates (its file with the overrides); a
// contact-angle request's is checked for a pair force.
core::Scene calibration_scene(const CalibrationRequest& req);
// The store's latest surface-tension calibration when it gives an alpha1
// (one made with a target): what a contact-angle calibration without alpha1
// uses.
std::optional<db::ResultRecord> alpha1_calibration(db::Store& store);
// The request as a calibration study spec (named after its type).
StudySpec calibration_spec(const CalibrationRequest& req, db::Store& store);

// Runs the calibration and returns its JSON (what --out writes). With a
// store it is the calibration study (stored runs reused, runs and the
// calibration stored), and the JSON also holds calibration_id and the study's
// counts, and `study_done` sees the study's outcome; without one the runs are
// not kept. Throws std::runtime_error when the fit fails.
nlohmann::json run_calibration(const CalibrationRequest& req, db::Store* store,
                               const StudyProgressFn& progress = {},
                               const std::function<void(const StudyOutcome&)>& study_done = {});

}  // namespace dca::studies
