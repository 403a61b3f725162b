// Planning a study: the product of its varied parameters, each point a fully
// resolved and validated Scene with its identity hash (SHA-256 of the
// canonical physical scene plus the engine version), so a rerun finds the runs
// already stored and an interrupted study resumes.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/scene.hpp"
#include "db/store.hpp"
#include "studies/study_spec.hpp"

namespace dca::studies {

struct PlannedRun {
  std::size_t index = 0;
  nlohmann::json point = nlohmann::json::object();  // varied and linked values, repeat
  core::Scene scene;
  std::string hash;
};

struct Plan {
  StudySpec spec;
  std::string spec_hash;
  nlohmann::json calibrations = nlohmann::json::object();  // values read from the store
  std::vector<PlannedRun> runs;
};

// The scene as it enters a run's identity: every physical value resolved,
// without the name, description, thread count and output settings (results are
// identical for any thread count; see the determinism test).
nlohmann::json canonical_scene(const core::Scene& s);
std::string run_hash(const core::Scene& s);

// What a calibration is valid for: resolution, kernel and pair-force law of its
// scene. A study that uses the calibration must match it.
nlohmann::json model_of(const core::Scene& s);

// Throws SpecError when a point's scene is invalid (naming the point and the
// scene path) or a calibration the spec uses is not in the store.
Plan plan_study(const StudySpec& spec, db::Store* store = nullptr);

}  // namespace dca::studies
