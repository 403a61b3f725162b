// dca run: one scene, its measured quantities, optionally every sample as CSV.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/progress.hpp"
#include "cli/verbs.hpp"
#include "core/scene_io/scene_json.hpp"
#include "core/simulation.hpp"
#include "studies/run_json.hpp"

using nlohmann::json;

namespace dca::cli {
namespace {

void write_samples_csv(const std::string& path, const dca::core::RunResult& r) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write '" + path + "'");
  f.precision(10);
  f << "t,step";
  if (!r.samples.empty())
    for (const auto& kv : r.samples.front().values) f << ',' << kv.first;
  f << '\n';
  for (const auto& s : r.samples) {
    f << s.t << ',' << s.step;
    for (const auto& kv : s.values) f << ',' << kv.second;
    f << '\n';
  }
}

int cmd_run(const std::string& path, const std::vector<std::string>& sets,
            const std::string& samples_csv, const std::string& gamma_from, const Common& c) {
  dca::core::Scene scene = dca::core::load_scene(path, sets);
  if (c.threads) scene.threads = c.threads;
  if (!gamma_from.empty()) {
    auto* tube = scene.probe<dca::core::TubeProbeSpec>();
    if (!tube || !scene.forces.pair_force)
      throw std::invalid_argument("--gamma-from needs a scene with a tube probe and a pair force");
    tube->gamma = gamma_from_calibration(gamma_from, scene.forces.pair_force->strengths.alpha1);
  }
  dca::cli::ProgressPrinter pp(!c.quiet);
  dca::core::Simulation<2> sim(scene);
  const auto r = sim.run(std::ref(pp));
  pp.done();
  if (!samples_csv.empty()) write_samples_csv(samples_csv, r);
  const json j = studies::run_to_json(scene, r);
  for (const auto& w : r.warnings) std::fprintf(stderr, "dca: warning: %s\n", w.c_str());
  if (c.json_out) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("%-22s %s\n", "scene", scene.name.c_str());
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (it.key() == "scene" || (it.key() == "detail" && r.detail.empty())) continue;
      if (it->is_number_float())
        std::printf("%-22s %.6g\n", it.key().c_str(), it->get<double>());
      else
        std::printf("%-22s %s\n", it.key().c_str(),
                    it->is_string() ? it->get<std::string>().c_str() : it->dump().c_str());
    }
  }
  return dca::core::is_failure(r.reason) ? 2 : 0;
}

struct RunArgs {
  std::string scene, samples_csv, gamma_from;
  std::vector<std::string> sets;
};

}  // namespace

Verb add_run(CLI::App& app, Common& c) {
  auto a = std::make_shared<RunArgs>();
  auto* run = app.add_subcommand("run", "run one scene and print its measured quantities");
  run->add_option("scene", a->scene, "scene JSON file")->required()->check(CLI::ExistingFile);
  run->add_option("--set", a->sets, "override a scene value: key.path=value (repeatable)");
  run->add_option("--samples", a->samples_csv, "write every probe sample to this CSV file");
  run->add_option("--gamma-from", a->gamma_from,
                  "tube probe: gamma for Ca from a surface-tension calibration's --out JSON, "
                  "interpolated at the scene's alpha1")
      ->check(CLI::ExistingFile);
  add_common(run, c);
  return {run, [a, &c] { return cmd_run(a->scene, a->sets, a->samples_csv, a->gamma_from, c); }};
}

}  // namespace dca::cli
