// What `dca run --json` prints for one run, and what the Python module's
// run() returns: the termination, counts, the engine's identity, the
// warnings and every summary value, in one place so the two front ends give
// the same keys and the same digits.
#pragma once

#include <nlohmann/json.hpp>

#include "core/run_result.hpp"
#include "core/scene.hpp"

namespace dca::studies {

nlohmann::json run_to_json(const core::Scene& scene, const core::RunResult& r);

}  // namespace dca::studies
