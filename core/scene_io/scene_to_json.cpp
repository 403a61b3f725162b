// A typed Scene back to the JSON that parse_scene reads (scene_json.hpp): every
// parameter explicit, defaults included, so a stored run's scene_json is the
// whole resolved scene and hashes and re-runs do not depend on defaults.
#include "core/scene_io/scene_json.hpp"

#include <type_traits>
#include <variant>

#include "core/scene_io/json_fields.hpp"

namespace dca::core {

using nlohmann::json;
using namespace json_fields;

json scene_to_json(const Scene& s) {
  json j;
  j["name"] = s.name;
  j["dimension"] = s.dimension;
  j["threads"] = s.threads;
  j["material"] = params_to_json(s.material);
  j["resolution"] = params_to_json(s.resolution);
  j["kernel"] = params_to_json(s.kernel);
  j["kernel"]["type"] = kKernelTypeOption.name_of(s.kernel.type);
  j["numerics"] = params_to_json(s.numerics);
  j["numerics"]["pair_precision"] = kPrecisionOption.name_of(s.numerics.pair_precision);
  j["density"] = kDensityOption.name_of(s.density);
  json f = json::object();
  if (s.forces.pressure)
    f["pressure"] = {{"wall", kWallPressureOption.name_of(s.forces.wall_pressure)}};
  if (s.forces.artificial_viscosity)
    f["artificial_viscosity"] = params_to_json(*s.forces.artificial_viscosity);
  if (s.forces.laminar_viscosity)
    f["laminar_viscosity"] = params_to_json(*s.forces.laminar_viscosity);
  if (s.forces.interfacial_viscosity) {
    // The quantity the scene gave is written, the other follows again on reading.
    const auto& iv = *s.forces.interfacial_viscosity;
    json o = params_to_json(iv);
    o.erase(iv.slip_given ? "eta_star" : "slip_length");
    o["weight"] = kInterfacialWeightOption.name_of(iv.weight);
    f["interfacial_viscosity"] = o;
  }
  if (s.forces.pair_force) {
    const auto& pf = *s.forces.pair_force;
    json pj = std::visit(
        [](const auto& l) {
          using L = std::decay_t<decltype(l)>;
          if constexpr (std::is_same_v<L, NoPairForce>)
            return json::object();
          else {
            json o = params_to_json(l);
            o["law"] = L::kName;
            return o;
          }
        },
        pf.law);
    pj["alpha1"] = pf.strengths.alpha1;
    pj["alpha2"] = pf.strengths.alpha2;
    f["pair_force"] = pj;
  }
  if (s.forces.gravity) f["gravity"] = params_to_json(*s.forces.gravity);
  if (s.forces.wall_repulsion) f["wall_repulsion"] = params_to_json(*s.forces.wall_repulsion);
  j["forces"] = f;
  json blocks = json::array();
  for (const auto& b : s.blocks)
    blocks.push_back({{"phase", kPhaseOption.name_of(b.phase)},
                      {"origin", {b.origin[0], b.origin[1]}},
                      {"cells", {b.cells[0], b.cells[1]}},
                      {"velocity", {b.velocity[0], b.velocity[1]}},
                      {"start_time", b.start_time}});
  j["geometry"] = {{"blocks", blocks}, {"domain_margin", s.domain_margin}};
  // Written only when used, so scenes without them keep their run identity.
  if (s.jitter > 0) j["geometry"]["jitter"] = s.jitter, j["geometry"]["seed"] = s.seed;
  // Written only when set, so that scenes from before the guards keep their
  // identity (run hashes) at the default bounds.
  if (const json st = params_to_json(s.stability);
      st != params_to_json(with_defaults<StabilitySpec>()))
    j["stability"] = st;
  j["time"] = params_to_json(s.time);
  if (s.droplet_probe) j["probes"]["droplet"] = params_to_json(*s.droplet_probe);
  if (s.sessile_probe) j["probes"]["sessile"] = params_to_json(*s.sessile_probe);
  if (s.slip_probe) j["probes"]["slip"] = params_to_json(*s.slip_probe);
  if (s.tube_probe) j["probes"]["tube"] = params_to_json(*s.tube_probe);
  if (s.steady) j["stop"]["steady"] = params_to_json(*s.steady);
  if (s.substrate) {
    j["substrate"] = params_to_json(*s.substrate);
    j["substrate"]["direction"] = kDirectionOption.name_of(s.substrate->direction);
  }
  j["output"]["vtk"] = params_to_json(s.vtk);
  j["output"]["vtk"]["dir"] = s.vtk.dir;
  return j;
}

}  // namespace dca::core
