// dca force-profile and dca params: what a scene's models are, without running them.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/progress.hpp"
#include "cli/verbs.hpp"
#include "core/options.hpp"
#include "core/scene.hpp"
#include "core/scene_io/aliases.hpp"
#include "core/scene_io/scene_json.hpp"

using nlohmann::json;

namespace dca::cli {
namespace {

template <class T>
void print_params(const char* section, json& out, bool table) {
  for (const auto& spec : T::kParams) {
    if (table)
      std::printf("  %-40s %-8s %-12g %-22s %s\n",
                  (std::string(section) + "." + std::string(spec.name)).c_str(),
                  std::string(spec.unit).c_str(), spec.def, spec.range_text().c_str(),
                  std::string(spec.description).c_str());
    out.push_back({{"key", std::string(section) + "." + std::string(spec.name)},
                   {"unit", spec.unit},
                   {"default", spec.def},
                   {"range", spec.range_text()},
                   {"description", spec.description}});
  }
}

}  // namespace

int cmd_force_profile(const std::string& path, const std::vector<std::string>& sets,
                      const Common& c) {
  dca::core::Scene scene = dca::core::load_scene(path, sets);
  if (!scene.forces.pair_force) throw std::invalid_argument("the scene has no pair_force");
  dca::core::PairLaw law = scene.forces.pair_force->law;
  const double L0 = scene.resolution.L0, h = scene.resolution.h();
  const double alpha1 = scene.forces.pair_force->strengths.alpha1;
  std::visit(
      [&](auto& l) {
        if constexpr (!std::is_same_v<std::decay_t<decltype(l)>, dca::core::NoPairForce>) {
          l.dim = 2;
          l.prepare(h, L0);
        }
      },
      law);
  const auto fp = dca::core::force_profile(law);
  const double per_alpha_gamma = dca::core::mean_field_gamma_per_alpha(law, L0);
  const double virial = dca::core::mean_field_virial_per_alpha(law, L0);
  const char* name =
      std::visit([](const auto& l) { return std::decay_t<decltype(l)>::kName; }, law);
  json rows = json::array();
  for (double q = 0; q <= fp.range / L0 + 1e-9; q += 0.25) {
    const double r = q * L0;
    const double f = std::visit([&](const auto& l) { return l.f(r); }, law);
    rows.push_back({{"r_over_L0", q}, {"force_per_alpha", f}, {"force", alpha1 * f}});
  }
  json j = {{"law", name},
            {"L0", L0},
            {"h", h},
            {"alpha1", alpha1},
            {"range_over_L0", fp.range / L0},
            {"f0_per_alpha", fp.f0},
            {"zero_crossing_over_L0", fp.r_zero / L0},
            {"minimum_over_L0", fp.r_min / L0},
            {"f_min_per_alpha", fp.f_min},
            {"mean_field_gamma", per_alpha_gamma * alpha1},
            {"mean_field_virial_pressure", virial * alpha1},
            {"profile", rows}};
  if (c.json_out) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf("pair force %s at L0 = %g m, h = %g m, alpha1 = %g J (positive = repulsive)\n", name,
              L0, h, alpha1);
  std::printf("%10s %16s %16s\n", "r/L0", "F/alpha [1/m]", "F [N/m depth]");
  for (const auto& r : rows)
    std::printf("%10.2f %16.6g %16.6g\n", r["r_over_L0"].get<double>(),
                r["force_per_alpha"].get<double>(), r["force"].get<double>());
  std::printf(
      "core F(0)/alpha %.6g 1/m; zero crossing %.3f L0; minimum %.6g 1/m at %.3f L0; range %.2f "
      "L0\n",
      fp.f0, fp.r_zero / L0, fp.f_min, fp.r_min / L0, fp.range / L0);
  std::printf("mean field at n = 1/L0^2: gamma %.4g N/m, virial pressure %.4g Pa\n",
              per_alpha_gamma * alpha1, virial * alpha1);
  return 0;
}

// Every scene parameter from the models' own declarations: the same tables
// drive parsing and validation, so this list cannot drift from what is accepted.
int cmd_params(const Common& c) {
  using namespace dca::core;
  json out = json::array();
  const bool t = !c.json_out;
  if (t)
    std::printf("  %-40s %-8s %-12s %-22s %s\n", "key", "unit", "default", "allowed",
                "description");
  print_params<Material>("material", out, t);
  print_params<Resolution>("resolution", out, t);
  print_params<KernelSpec>("kernel", out, t);
  print_params<NumericsSpec>("numerics", out, t);
  print_params<StabilitySpec>("stability", out, t);
  print_params<MonaghanViscosity>("forces.artificial_viscosity", out, t);
  print_params<MorrisViscosity>("forces.laminar_viscosity", out, t);
  print_params<InterfacialViscosity>("forces.interfacial_viscosity", out, t);
  print_params<PairStrengthParams>("forces.pair_force", out, t);
  print_params<TartakovskyPanchenko>("forces.pair_force[law=tartakovsky_panchenko]", out, t);
  print_params<PaperPotential>("forces.pair_force[law=paper_potential]", out, t);
  print_params<LiuMeakinHuang>("forces.pair_force[law=liu_meakin_huang]", out, t);
  print_params<Gravity>("forces.gravity", out, t);
  print_params<MonaghanKajtarWall>("forces.wall_repulsion", out, t);
  print_params<SubstrateSpec>("substrate", out, t);
  print_params<TimeSpec>("time", out, t);
  for_each_probe([&](auto tag) {
    using Spec = typename decltype(tag)::type;
    print_params<Spec>(("probes." + std::string(Spec::kKey)).c_str(), out, t);
  });
  print_params<SteadySpec>("stop.steady", out, t);
  print_params<VtkSpec>("output.vtk", out, t);
  // Enumerated options and short names: the tables parsing and --set read.
  if (t) std::printf("\nenumerated options (the first value is the default):\n");
  for (const auto& o : scene_options()) {
    json values = json::array();
    if (t) std::printf("  %-40s %s\n", o.key.c_str(), o.description.c_str());
    for (const auto& [name, description] : o.values) {
      if (t) std::printf("      %-36s %s\n", name.c_str(), description.c_str());
      values.push_back({{"name", name}, {"description", description}});
    }
    out.push_back({{"key", o.key},
                   {"default", o.default_name},
                   {"allowed", values},
                   {"description", o.description}});
  }
  if (t) std::printf("\nshort names (--set NAME=VALUE and study specs):\n");
  for (const auto& a : scene_aliases()) {
    if (t) std::printf("  %-40s %s\n", std::string(a.name).c_str(), std::string(a.path).c_str());
    out.push_back({{"alias", a.name}, {"key", a.path}});
  }
  if (c.json_out) std::cout << out.dump(2) << "\n";
  return 0;
}

}  // namespace dca::cli
