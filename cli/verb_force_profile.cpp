// dca force-profile: a scene's pair force F(r) tabulated, and its mean-field
// surface tension and virial pressure, without running the scene.
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/verbs.hpp"
#include "core/scene.hpp"
#include "core/scene_io/scene_json.hpp"

using nlohmann::json;

namespace dca::cli {
namespace {

int cmd_force_profile(const std::string& path, const std::vector<std::string>& sets,
                      const Common& c) {
  dca::core::Scene scene = dca::core::load_scene(path, sets);
  if (!scene.forces.pair_force) throw std::invalid_argument("the scene has no pair_force");
  const double L0 = scene.resolution.L0, h = scene.resolution.h();
  const double alpha1 = scene.forces.pair_force->strengths.alpha1;
  const dca::core::PreparedPairLaw law =
      dca::core::prepare_law(scene.forces.pair_force->law, h, L0, 2);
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

struct ForceProfileArgs {
  std::string scene;
  std::vector<std::string> sets;
};

}  // namespace

Verb add_force_profile(CLI::App& app, Common& c) {
  auto a = std::make_shared<ForceProfileArgs>();
  auto* fpc = app.add_subcommand("force-profile",
                                 "tabulate a scene's pair force F(r) and its mean-field values");
  fpc->add_option("scene", a->scene, "scene JSON file")->required()->check(CLI::ExistingFile);
  fpc->add_option("--set", a->sets, "override a scene value: key.path=value (repeatable)");
  add_common(fpc, c);
  return {fpc, [a, &c] { return cmd_force_profile(a->scene, a->sets, c); }};
}

}  // namespace dca::cli
