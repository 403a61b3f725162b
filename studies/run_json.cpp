#include "studies/run_json.hpp"

#include <algorithm>

#include "core/physics_version.hpp"
#include "core/version.hpp"

namespace dca::studies {

nlohmann::json run_to_json(const core::Scene& scene, const core::RunResult& r) {
  nlohmann::json j = {{"scene", scene.name},
                      {"termination", core::to_string(r.reason)},
                      {"detail", r.detail},
                      {"steps", r.steps},
                      {"t", r.t},
                      {"wall_s", r.wall_s},
                      {"particles", r.particles},
                      {"neighbours_mean", r.neighbours_mean},
                      {"steps_per_s", r.steps / std::max(r.wall_s, 1e-9)}};
  j["engine"] = {{"version", core::version()},
                 {"physics_version", core::kPhysicsVersion},
                 {"git_hash", core::git_hash()}};
  j["warnings"] = r.warnings;
  for (const auto& [k, v] : r.summary) j[k] = v;
  // A tube's gamma is the one its Ca was computed with (an input); a free
  // droplet's, in the summary, is measured.
  if (const auto* tube = scene.probe<core::TubeProbeSpec>()) j["gamma"] = tube->gamma;
  return j;
}

}  // namespace dca::studies
