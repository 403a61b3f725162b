// Scene JSON <-> typed Scene. Every field is validated against its declared
// ParamSpec; errors name the JSON pointer, the allowed range and, for unknown
// keys, the closest known key.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/scene.hpp"

namespace dca::core {

Scene parse_scene(const nlohmann::json& j);
// Reads a scene file, applies "key.path=value" overrides, then validates.
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides = {});
nlohmann::json read_json_file(const std::string& path);
// Scene and study files nest a few levels; a document nested deeper than
// kMaxJsonDepth is refused (SceneError naming `what`) before any code that
// walks it recursively (dump, merge_patch, comparisons) can exhaust the stack.
inline constexpr int kMaxJsonDepth = 64;
void check_json_depth(const nlohmann::json& j, const std::string& what);
// The fully resolved scene (every default filled in): what a run record stores.
nlohmann::json scene_to_json(const Scene& s);
// "forces.pair_force.alpha1=3e-4": sets that member, creating objects as needed.
// The value is read as JSON when it parses (numbers, true, [1,2]) else as a string.
void apply_override(nlohmann::json& j, const std::string& assignment);
// The dotted path an override of `name` (a short name or a path) sets in scene j.
std::string override_path(const nlohmann::json& j, const std::string& name);

}  // namespace dca::core
