#include <algorithm>
// dca calibrate surface-tension: alpha1 -> gamma with the free droplet.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/progress.hpp"
#include "cli/verbs.hpp"
#include "core/scene_io/scene_json.hpp"
#include "core/version.hpp"
#include "studies/contact_angle.hpp"
#include "studies/surface_tension.hpp"

using nlohmann::json;

namespace dca::cli {
namespace {

// "[run 3/7 alpha1 = 2.85e-4 J] step ..." on stderr for each run of a calibration.
studies::CalibrationProgress calibration_progress(ProgressPrinter& pp, const char* param) {
  studies::CalibrationProgress prog;
  prog.run_started = [&pp, param](std::size_t k, std::size_t n, double a) {
    pp.done();
    char buf[96];
    std::snprintf(buf, sizeof buf, "[run %zu/%zu %s = %.3g J] ", k + 1, n, param, a);
    pp.set_prefix(buf);
  };
  prog.run_progress = std::ref(pp);
  return prog;
}

}  // namespace
int cmd_calibrate_gamma(const std::string& scene_path, std::vector<double> alpha1,
                        const std::vector<std::string>& sets, std::optional<double> target,
                        const std::string& out, const Common& c) {
  dca::core::Scene scene = dca::core::load_scene(scene_path, sets);
  if (c.threads) scene.threads = c.threads;
  if (alpha1.empty()) alpha1 = dca::studies::paper_alpha1_values();
  dca::cli::ProgressPrinter pp(!c.quiet);
  const auto prog = calibration_progress(pp, "alpha1");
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
  j["engine"] = {{"version", dca::core::version()}, {"git_hash", dca::core::git_hash()}};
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

double alpha1_from_calibration(const std::string& path) {
  const json j = core::read_json_file(path);
  for (const char* key : {"alpha1_for_target_interp", "alpha1_for_target"})
    if (j.contains(key) && j[key].is_number()) return j[key].get<double>();
  throw std::invalid_argument("'" + path +
                              "' holds no alpha1_for_target: run dca calibrate surface-tension "
                              "--target-gamma G --out FILE.json first");
}

double gamma_from_calibration(const std::string& path, double alpha1) {
  const json j = core::read_json_file(path);
  if (!j.contains("points") || !j["points"].is_array() || j["points"].size() < 2)
    throw std::invalid_argument("'" + path +
                                "' holds no calibration points: use the --out file of dca "
                                "calibrate surface-tension");
  std::vector<std::pair<double, double>> pts;
  for (const auto& p : j["points"]) {
    if (!p.contains("alpha1") || !p.contains("gamma") || !p["alpha1"].is_number() ||
        !p["gamma"].is_number())
      throw std::invalid_argument("'" + path + "': a point lacks a numeric alpha1 or gamma");
    pts.emplace_back(p["alpha1"].get<double>(), p["gamma"].get<double>());
  }
  std::sort(pts.begin(), pts.end());
  for (std::size_t k = 0; k + 1 < pts.size(); ++k)
    if (alpha1 >= pts[k].first && alpha1 <= pts[k + 1].first) {
      const double f = (alpha1 - pts[k].first) / (pts[k + 1].first - pts[k].first);
      return pts[k].second + f * (pts[k + 1].second - pts[k].second);
    }
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "the scene's alpha1 = %g J is outside the calibrated range [%g, %g] J", alpha1,
                pts.front().first, pts.back().first);
  throw std::invalid_argument("'" + path + "': " + buf);
}

int cmd_calibrate_theta(const std::string& scene_path, std::vector<double> alpha2,
                        std::optional<double> alpha1, const std::string& alpha1_from,
                        const std::vector<std::string>& sets, std::optional<double> target,
                        const std::string& out, const Common& c) {
  core::Scene scene = core::load_scene(scene_path, sets);
  if (c.threads) scene.threads = c.threads;
  if (!scene.forces.pair_force) throw std::invalid_argument("the scene has no pair_force");
  if (!alpha1_from.empty()) alpha1 = alpha1_from_calibration(alpha1_from);
  if (alpha1) scene.forces.pair_force->strengths.alpha1 = *alpha1;
  const double a1 = scene.forces.pair_force->strengths.alpha1;
  if (alpha2.empty())
    for (double f : studies::default_alpha2_fractions()) alpha2.push_back(f * a1);
  ProgressPrinter pp(!c.quiet);
  const auto prog = calibration_progress(pp, "alpha2");
  const auto res = studies::calibrate_contact_angle(scene, alpha2, target, prog);
  pp.done();
  auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  json pts = json::array();
  for (const auto& p : res.points)
    pts.push_back({{"alpha2", p.alpha2},
                   {"theta_s", num(p.theta_s)},
                   {"theta_std", num(p.theta_std)},
                   {"theta_left", num(p.theta_left)},
                   {"theta_right", num(p.theta_right)},
                   {"rms_left", num(p.rms_left)},
                   {"rms_right", num(p.rms_right)},
                   {"foot_left", num(p.foot_left)},
                   {"foot_right", num(p.foot_right)},
                   {"steps", p.steps},
                   {"t", p.t},
                   {"wall_s", p.wall_s},
                   {"termination", p.termination}});
  json j = {{"scene", res.scene},
            {"alpha1", res.alpha1},
            {"points", pts},
            {"fit",
             {{"model", "cos(theta_s) = slope * alpha2 + intercept"},
              {"slope", res.fit.slope},
              {"intercept", res.fit.intercept},
              {"r2", res.fit.r2}}},
            {"wall_s", res.wall_s}};
  j["engine"] = {{"version", core::version()}, {"git_hash", core::git_hash()}};
  if (target) {
    j["target_theta"] = *target;
    j["alpha2_for_target"] = res.alpha2_for_target ? json(*res.alpha2_for_target) : json(nullptr);
    j["alpha2_for_target_interp"] =
        res.alpha2_for_target_interp ? json(*res.alpha2_for_target_interp) : json(nullptr);
  }
  if (!out.empty()) {
    std::ofstream f(out);
    if (!f) throw std::runtime_error("cannot write '" + out + "'");
    f << j.dump(2) << '\n';
  }
  if (c.json_out) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf("contact-angle calibration (%s, alpha1 = %.4g J)\n", res.scene.c_str(), res.alpha1);
  std::printf("%12s %9s %9s %9s %8s %9s %9s %8s %8s  %s\n", "alpha2 [J]", "theta_s", "left",
              "right", "+-", "rms [L0]", "foot[L0]", "steps", "wall [s]", "termination");
  const double L0 = scene.resolution.L0;
  for (const auto& p : res.points)
    std::printf("%12.4g %9.2f %9.2f %9.2f %8.2f %9.2f %9.1f %8ld %8.1f  %s\n", p.alpha2, p.theta_s,
                p.theta_left, p.theta_right, p.theta_std, 0.5 * (p.rms_left + p.rms_right) / L0,
                std::max(p.foot_left, p.foot_right) / L0, p.steps, p.wall_s, p.termination.c_str());
  std::printf("fit cos(theta_s) = k alpha2 + b:  k = %.5g 1/J  b = %.5g  R^2 = %.5f\n",
              res.fit.slope, res.fit.intercept, res.fit.r2);
  if (target) {
    if (res.alpha2_for_target)
      std::printf("alpha2 for theta_s = %.2f deg: %.5g J (line)\n", *target,
                  *res.alpha2_for_target);
    if (res.alpha2_for_target_interp)
      std::printf("alpha2 for theta_s = %.2f deg: %.5g J (between measured points)\n", *target,
                  *res.alpha2_for_target_interp);
    else
      std::printf("alpha2 for theta_s = %.2f deg: outside the measured angles (or not monotone)\n",
                  *target);
  }
  std::printf("total wall time %.1f s\n", res.wall_s);
  return 0;
}

}  // namespace dca::cli
