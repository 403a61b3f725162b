#include <sstream>
#include <string>

#include "core/errors.hpp"
#include "core/scene_io/aliases.hpp"
#include "core/scene_io/scene_json.hpp"

namespace dca::core {

namespace {

// An array (geometry.blocks) is indexed by a whole number below its size: an
// override changes an element, it never appends one.
nlohmann::json& array_element(nlohmann::json& array, const std::string& part,
                              const std::string& path) {
  const bool digits = !part.empty() && part.find_first_not_of("0123456789") == std::string::npos;
  if (!digits || part.size() > 9 || std::stoul(part) >= array.size())
    throw SceneError(
        path, "override index '" + part + "' into an array of " + std::to_string(array.size()) +
                  " elements" +
                  (array.empty() ? std::string(" (nothing to change)")
                                 : ": allowed 0 to " + std::to_string(array.size() - 1)));
  return array[std::stoul(part)];
}

}  // namespace

// slip_length is the wall's slip length: the interfacial force's where the
// scene has one, else the laminar viscosity's navier wall.
std::string override_path(const nlohmann::json& j, const std::string& name) {
  const std::string key = expand_alias(name);
  if (key == "forces.interfacial_viscosity.slip_length" && j.is_object() && j.contains("forces") &&
      j["forces"].is_object() && !j["forces"].contains("interfacial_viscosity") &&
      j["forces"].contains("laminar_viscosity"))
    return "forces.laminar_viscosity.slip_length";
  return key;
}

// A short name (aliases.hpp) stands for its scene path. eta_star and
// slip_length replace one another, as a scene gives exactly one of them.
void apply_override(nlohmann::json& j, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw SceneError("", "override '" + assignment + "' is not of the form key.path=value");
  const std::string key = override_path(j, assignment.substr(0, eq));
  const std::string text = assignment.substr(eq + 1);
  if (key == "forces.interfacial_viscosity.eta_star" ||
      key == "forces.interfacial_viscosity.slip_length") {
    const bool eta = key.ends_with("eta_star");
    if (j.is_object() && j.contains("forces") && j["forces"].is_object() &&
        j["forces"].contains("interfacial_viscosity") &&
        j["forces"]["interfacial_viscosity"].is_object())
      j["forces"]["interfacial_viscosity"].erase(eta ? "slip_length" : "eta_star");
  }
  nlohmann::json value;
  try {
    value = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception&) {
    value = text;  // not JSON (or a number beyond double range): validation names it
  }
  nlohmann::json* node = &j;
  std::stringstream ss(key);
  std::string part, path;
  std::vector<std::string> parts;
  while (std::getline(ss, part, '.')) parts.push_back(part);
  if (key.back() == '.') parts.emplace_back();
  for (std::size_t k = 0; k < parts.size(); ++k) {
    if (parts[k].empty()) throw SceneError("", "override key '" + key + "' has an empty part");
    path += "/" + parts[k];
    if (node->is_array()) {
      node = &array_element(*node, parts[k], path);
      if (k + 1 == parts.size()) *node = value;
      continue;
    }
    if (!node->is_object()) throw SceneError(path, "override descends into a non-object");
    if (k + 1 == parts.size()) {
      (*node)[parts[k]] = value;
    } else {
      if (!node->contains(parts[k])) (*node)[parts[k]] = nlohmann::json::object();
      node = &(*node)[parts[k]];
    }
  }
}

}  // namespace dca::core
