// A study spec (JSON): a scene, fixed overrides, the parameters to vary (lists,
// ranges with linear or log spacing; the plan is their product), linked
// parameters (eta* = 0.075 eta), probes and stop rules merged into the scene,
// repeats, and optionally values read from the store's calibrations.
// studies/README.md documents every key with an example.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace dca::studies {

// Bad spec input; the message starts with the spec's name and JSON path.
class SpecError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

enum class StudyType { sweep, surface_tension, contact_angle };
const char* to_string(StudyType t);

struct VaryAxis {
  std::string param;                   // dotted scene path, after short names
  std::vector<nlohmann::json> values;  // numbers or strings
  std::string times;                   // "": values as given; else multiplied by that parameter
};

struct LinkedParam {
  std::string param, from;  // param = factor * from (both dotted scene paths)
  double factor = 1;
};

struct StudySpec {
  std::string name, description, cost;
  StudyType type = StudyType::sweep;
  std::string scene_path;                         // resolved against the spec's folder
  nlohmann::json scene_json;                      // the scene file as read
  nlohmann::json set = nlohmann::json::object();  // dotted path -> value
  nlohmann::json probes, stop, time;              // merged into the scene (null: absent)
  std::vector<VaryAxis> vary;
  std::vector<LinkedParam> linked;
  std::vector<std::string> use_calibrations;  // alpha1, alpha2, gamma
  int repeats = 1;
  std::optional<double> target;  // gamma (N/m) or theta_s (deg) for a calibration
  nlohmann::json source;         // the spec as given, for the store
};

// A short name's scene path (core/scene_io/aliases.hpp, shared with --set).
std::string expand_param(const std::string& name);

// Throws SpecError naming the JSON path, the allowed values or range.
StudySpec parse_study_spec(const nlohmann::json& j, const std::string& base_dir,
                           const std::string& label = "study spec");
StudySpec load_study_spec(const std::string& path);

}  // namespace dca::studies
