#include "core/scene_io/aliases.hpp"

namespace dca::core {

const std::vector<Alias>& scene_aliases() {
  static const std::vector<Alias> aliases{
      {"alpha1", "forces.pair_force.alpha1"},
      {"alpha2", "forces.pair_force.alpha2"},
      {"eta_star", "forces.interfacial_viscosity.eta_star"},
      {"slip_length", "forces.interfacial_viscosity.slip_length"},
      {"zeta", "forces.contact_line_friction.zeta"},
      {"eta", "material.eta"},
      {"speed", "substrate.speed"},
      {"direction", "substrate.direction"},
  };
  return aliases;
}

std::string expand_alias(const std::string& key) {
  for (const auto& a : scene_aliases())
    if (a.name == key) return std::string(a.path);
  return key;
}

}  // namespace dca::core
