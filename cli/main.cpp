// dca: the command-line front end. Each verb prints a short table, or with
// --json one JSON object on stdout; progress goes to stderr.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/progress.hpp"
#include "core/errors.hpp"
#include "core/scene_io/scene_json.hpp"
#include "core/simulation.hpp"
#include "studies/surface_tension.hpp"

using nlohmann::json;

namespace {

struct Common {
  bool json_out = false, quiet = false;
  unsigned threads = 0;
};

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
            const std::string& samples_csv, const Common& c) {
  dca::core::Scene scene = dca::core::load_scene(path, sets);
  if (c.threads) scene.threads = c.threads;
  dca::cli::ProgressPrinter pp(!c.quiet);
  dca::core::Simulation<2> sim(scene);
  const auto r = sim.run(std::ref(pp));
  pp.done();
  if (!samples_csv.empty()) write_samples_csv(samples_csv, r);
  json j = {{"scene", scene.name},
            {"termination", dca::core::to_string(r.reason)},
            {"detail", r.detail},
            {"steps", r.steps},
            {"t", r.t},
            {"wall_s", r.wall_s},
            {"particles", r.particles},
            {"neighbours_mean", r.neighbours_mean},
            {"steps_per_s", r.steps / std::max(r.wall_s, 1e-9)}};
  for (const auto& [k, v] : r.summary) j[k] = v;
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

int cmd_calibrate_gamma(const std::string& scene_path, std::vector<double> alpha1,
                        const std::vector<std::string>& sets, std::optional<double> target,
                        const std::string& out, const Common& c) {
  dca::core::Scene scene = dca::core::load_scene(scene_path, sets);
  if (c.threads) scene.threads = c.threads;
  if (alpha1.empty()) alpha1 = dca::studies::paper_alpha1_values();
  dca::cli::ProgressPrinter pp(!c.quiet);
  dca::studies::CalibrationProgress prog;
  prog.run_started = [&](std::size_t k, std::size_t n, double a) {
    pp.done();
    char buf[96];
    std::snprintf(buf, sizeof buf, "[run %zu/%zu alpha1 = %.3g J] ", k + 1, n, a);
    pp.set_prefix(buf);
  };
  prog.run_progress = std::ref(pp);
  const auto res = dca::studies::calibrate_surface_tension(scene, alpha1, target, prog);
  pp.done();
  json pts = json::array();
  for (const auto& p : res.points)
    pts.push_back({{"alpha1", p.alpha1},
                   {"gamma", std::isfinite(p.gamma) ? json(p.gamma) : json(nullptr)},
                   {"gamma_std", p.gamma_std},
                   {"radius", p.radius},
                   {"pressure_bulk", p.pressure_bulk},
                   {"shape_error", p.shape_error},
                   {"steps", p.steps},
                   {"t", p.t},
                   {"wall_s", p.wall_s},
                   {"termination", p.termination}});
  json j = {{"scene", res.scene},
            {"points", pts},
            {"fit",
             {{"slope", res.fit.slope},
              {"intercept", res.fit.intercept},
              {"r2", res.fit.r2},
              {"slope_stderr", res.fit.slope_stderr},
              {"intercept_stderr", res.fit.intercept_stderr}}},
            {"wall_s", res.wall_s}};
  if (target) {
    j["target_gamma"] = *target;
    j["alpha1_for_target"] = res.alpha1_for_target ? json(*res.alpha1_for_target) : json(nullptr);
    j["alpha1_for_target_interp"] =
        res.alpha1_for_target_interp ? json(*res.alpha1_for_target_interp) : json(nullptr);
  }
  if (!out.empty()) {
    std::ofstream f(out);
    if (!f) throw std::runtime_error("cannot write '" + out + "'");
    if (out.size() > 4 && out.substr(out.size() - 4) == ".csv") {
      f << "alpha1,gamma,gamma_std,radius,pressure_bulk,shape_error,steps,t,wall_s,termination\n";
      for (const auto& p : res.points)
        f << p.alpha1 << ',' << p.gamma << ',' << p.gamma_std << ',' << p.radius << ','
          << p.pressure_bulk << ',' << p.shape_error << ',' << p.steps << ',' << p.t << ','
          << p.wall_s << ',' << p.termination << '\n';
    } else {
      f << j.dump(2) << '\n';
    }
  }
  if (c.json_out) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf("surface-tension calibration (%s)\n", res.scene.c_str());
  std::printf("%12s %12s %10s %10s %10s %8s %8s  %s\n", "alpha1 [J]", "gamma [N/m]", "+- [N/m]",
              "R [mm]", "shape_err", "steps", "wall [s]", "termination");
  for (const auto& p : res.points)
    std::printf("%12.4g %12.5g %10.2g %10.4f %10.4f %8ld %8.1f  %s\n", p.alpha1, p.gamma,
                p.gamma_std, p.radius * 1e3, p.shape_error, p.steps, p.wall_s,
                p.termination.c_str());
  std::printf(
      "fit gamma = k alpha1 + b:  k = %.5g 1/m (+- %.2g)  b = %.5g N/m (+- %.2g)  R^2 = %.5f\n",
      res.fit.slope, res.fit.slope_stderr, res.fit.intercept, res.fit.intercept_stderr, res.fit.r2);
  if (target) {
    if (res.alpha1_for_target)
      std::printf("alpha1 for gamma = %.4g N/m: %.5g J (linear fit)\n", *target,
                  *res.alpha1_for_target);
    else
      std::printf("alpha1 for gamma = %.4g N/m: none (flat fit)\n", *target);
    if (res.alpha1_for_target_interp)
      std::printf("alpha1 for gamma = %.4g N/m: %.5g J (between measured points)\n", *target,
                  *res.alpha1_for_target_interp);
    else
      std::printf(
          "alpha1 for gamma = %.4g N/m: target outside the measured gammas (or not monotone); "
          "only the linear extrapolation above\n",
          *target);
  }
  std::printf("total wall time %.1f s\n", res.wall_s);
  return 0;
}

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
  print_params<MonaghanViscosity>("forces.artificial_viscosity", out, t);
  print_params<PairStrengthParams>("forces.pair_force", out, t);
  print_params<TartakovskyPanchenko>("forces.pair_force[law=tartakovsky_panchenko]", out, t);
  print_params<PaperPotential>("forces.pair_force[law=paper_potential]", out, t);
  print_params<LiuMeakinHuang>("forces.pair_force[law=liu_meakin_huang]", out, t);
  print_params<Gravity>("forces.gravity", out, t);
  print_params<TimeSpec>("time", out, t);
  print_params<DropletProbeSpec>("probes.droplet", out, t);
  print_params<SteadySpec>("stop.steady", out, t);
  print_params<VtkSpec>("output.vtk", out, t);
  if (c.json_out) std::cout << out.dump(2) << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "dca: dynamic contact angle studies with a modified SPH model (Bao et al., "
      "arXiv:1804.02770)"};
  app.require_subcommand(1);
  Common c;
  auto add_common = [&](CLI::App* sub) {
    sub->add_flag("--json", c.json_out, "print one JSON object on stdout instead of a table");
    sub->add_flag("-q,--quiet", c.quiet, "no progress on stderr");
    sub->add_option("--threads", c.threads, "OpenMP threads (0 = all)")
        ->check(CLI::Range(0u, 1024u));
  };

  std::string scene_path;
  std::vector<std::string> sets;
  auto* run = app.add_subcommand("run", "run one scene and print its measured quantities");
  run->add_option("scene", scene_path, "scene JSON file")->required()->check(CLI::ExistingFile);
  run->add_option("--set", sets, "override a scene value: key.path=value (repeatable)");
  std::string samples_csv;
  run->add_option("--samples", samples_csv, "write every probe sample to this CSV file");
  add_common(run);

  auto* cal =
      app.add_subcommand("calibrate", "calibrate a force parameter against a measured property");
  cal->require_subcommand(1);
  auto* st = cal->add_subcommand("surface-tension",
                                 "alpha1 -> gamma with the free droplet (Young-Laplace)");
  std::vector<double> alpha1;
  std::optional<double> target;
  bool quick = false;
  std::string out, st_scene;
  st->add_option("--scene", st_scene, "free-droplet scene (default scenes/free_droplet.json)")
      ->check(CLI::ExistingFile);
  st->add_flag("--quick", quick,
               "coarser droplet (30 x 30 particles, scenes/free_droplet_quick.json)");
  st->add_option("--alpha1", alpha1,
                 "alpha1 values in J (default: the paper's 7 from 2e-5 to 5.5e-4)")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  st->add_option("--target-gamma", target, "report the alpha1 that gives this gamma (N/m)")
      ->check(CLI::PositiveNumber);
  st->add_option("--set", sets, "override a scene value: key.path=value (repeatable)");
  st->add_option("--out", out, "also write the points and fit to this file (.csv or .json)");
  add_common(st);

  std::string fp_scene;
  auto* fpc = app.add_subcommand("force-profile",
                                 "tabulate a scene's pair force F(r) and its mean-field values");
  fpc->add_option("scene", fp_scene, "scene JSON file")->required()->check(CLI::ExistingFile);
  fpc->add_option("--set", sets, "override a scene value: key.path=value (repeatable)");
  add_common(fpc);

  auto* prm =
      app.add_subcommand("params", "list every scene parameter: unit, default, allowed range");
  add_common(prm);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (*run) return cmd_run(scene_path, sets, samples_csv, c);
    if (*fpc) return cmd_force_profile(fp_scene, sets, c);
    if (*prm) return cmd_params(c);
    if (*st) {
      if (st_scene.empty())
        st_scene = std::string(DCA_SOURCE_DIR) +
                   (quick ? "/scenes/free_droplet_quick.json" : "/scenes/free_droplet.json");
      else if (quick)
        throw std::invalid_argument("--quick and --scene exclude each other");
      return cmd_calibrate_gamma(st_scene, alpha1, sets, target, out, c);
    }
  } catch (const dca::core::SceneError& e) {
    std::cerr << "dca: scene error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "dca: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
