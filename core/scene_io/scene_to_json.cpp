// A typed Scene back to the JSON that parse_scene reads (scene_json.hpp): every
// parameter explicit, defaults included, so a stored run's scene_json is the
// whole resolved scene and hashes and re-runs do not depend on defaults.
#include "core/scene_io/scene_json.hpp"

#include <string_view>
#include <tuple>
#include <type_traits>
#include <variant>

#include "core/scene_io/json_fields.hpp"

namespace dca::core {

using nlohmann::json;
using namespace json_fields;

namespace {

// A model's spec: its parameters (those it writes: a model may record only the
// quantity the scene gave) and its enumerated options by name.
template <class M>
bool written(const M& m, std::string_view key) {
  if constexpr (requires { m.written(key); })
    return m.written(key);
  else
    return true;
}
template <class M>
json model_to_json(const M& m) {
  json o = params_to_json(m);
  if constexpr (requires { m.written(std::string_view{}); })
    for (const auto& spec : M::kParams)
      if (!m.written(spec.name)) o.erase(std::string(spec.name));
  if constexpr (requires { M::kOptions; })
    std::apply(
        [&](const auto&... opt) {
          ((written(m, opt.name())
                ? (void)(o[std::string(opt.name())] = opt.option->name_of(m.*(opt.field)))
                : void()),
           ...);
        },
        M::kOptions);
  return o;
}

// The pair force: the law's parameters and name, and the strengths.
template <>
json model_to_json(const PairForce& pf) {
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
  return pj;
}

}  // namespace

json scene_to_json(const Scene& s) {
  json j;
  j["name"] = s.name;
  j["dimension"] = s.dimension;
  j["threads"] = s.threads;
  j["material"] = params_to_json(s.material);
  j["resolution"] = params_to_json(s.resolution);
  j["kernel"] = params_to_json(s.kernel);
  j["kernel"]["type"] = kKernelTypeOption.name_of(s.kernel.type);
  // Written only when smooth, so scenes with the paper's cut-off keep their run identity.
  if (s.kernel.cutoff != KernelCutoff::truncated)
    j["kernel"]["cutoff"] = kKernelCutoffOption.name_of(s.kernel.cutoff);
  j["numerics"] = params_to_json(s.numerics);
  j["numerics"]["pair_precision"] = kPrecisionOption.name_of(s.numerics.pair_precision);
  j["density"] = kDensityOption.name_of(s.density);
  json f = json::object();
  ForceModels::for_each([&]<class E>() {
    if (const auto& m = s.forces.*E::field) f[std::string(E::Model::kKey)] = model_to_json(*m);
  });
  j["forces"] = f;
  json blocks = json::array();
  for (const auto& b : s.blocks) {
    json jb = {{"phase", kPhaseOption.name_of(b.phase)},
               {"origin", {b.origin[0], b.origin[1]}},
               {"velocity", {b.velocity[0], b.velocity[1]}},
               {"start_time", b.start_time}};
    if (b.size)
      jb["size"] = {(*b.size)[0], (*b.size)[1]};
    else
      jb["cells"] = {b.cells[0], b.cells[1]};
    blocks.push_back(jb);
  }
  j["geometry"] = {{"blocks", blocks}, {"domain_margin", s.domain_margin}};
  if (s.periodic_x) j["geometry"]["periodic_x"] = {(*s.periodic_x)[0], (*s.periodic_x)[1]};
  // Written only when used, so scenes without them keep their run identity.
  if (s.jitter > 0) j["geometry"]["jitter"] = s.jitter, j["geometry"]["seed"] = s.seed;
  // Written only when set, so that scenes from before the guards keep their
  // identity (run hashes) at the default bounds.
  if (const json st = params_to_json(s.stability);
      st != params_to_json(with_defaults<StabilitySpec>()))
    j["stability"] = st;
  j["time"] = params_to_json(s.time);
  // Written only when used, so scenes without a gentle start keep their run identity.
  if (s.time.relax == 0) j["time"].erase("relax"), j["time"].erase("relax_tau");
  if (s.probe_spec)
    std::visit(
        [&](const auto& p) {
          j["probes"][std::string(std::decay_t<decltype(p)>::kKey)] = model_to_json(p);
        },
        *s.probe_spec);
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
