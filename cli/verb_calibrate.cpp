// dca calibrate surface-tension: alpha1 -> gamma with the free droplet.
// dca calibrate contact-angle: alpha2 -> theta_s with the sessile droplet.
// With --db both run as studies: runs are cached in the store by hash, and the
// calibration is stored there for later steps (contact-angle reads alpha1 from it).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/progress.hpp"
#include "cli/verbs.hpp"
#include "core/scene_io/scene_json.hpp"
#include "db/store.hpp"
#include "studies/calibration_json.hpp"
#include "studies/contact_angle.hpp"
#include "studies/study_spec.hpp"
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

double num(const json& v) {
  return v.is_number() ? v.get<double>() : NAN;
}

// The --set overrides as a spec's "set" object (values read as JSON when they parse).
json sets_object(const std::vector<std::string>& sets) {
  json o = json::object();
  for (const auto& s : sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0)
      throw std::invalid_argument("--set '" + s + "' is not of the form key.path=value");
    json v;
    try {
      v = json::parse(s.substr(eq + 1));
    } catch (const json::exception&) {
      v = s.substr(eq + 1);
    }
    o[s.substr(0, eq)] = v;
  }
  return o;
}

void write_out(const std::string& out, const json& j, bool csv_gamma) {
  if (out.empty()) return;
  std::ofstream f(out);
  if (!f) throw std::runtime_error("cannot write '" + out + "'");
  if (csv_gamma && out.size() > 4 && out.substr(out.size() - 4) == ".csv") {
    f << "alpha1,gamma,gamma_std,radius,pressure_bulk,shape_error,steps,t,wall_s,termination\n";
    for (const auto& p : j["points"])
      f << num(p["alpha1"]) << ',' << num(p["gamma"]) << ',' << num(p["gamma_std"]) << ','
        << num(p["radius"]) << ',' << num(p["pressure_bulk"]) << ',' << num(p["shape_error"]) << ','
        << p["steps"].get<long>() << ',' << num(p["t"]) << ',' << num(p["wall_s"]) << ','
        << p["termination"].get<std::string>() << '\n';
  } else {
    f << j.dump(2) << '\n';
  }
}

void print_gamma(const json& j) {
  std::printf("surface-tension calibration (%s)\n", j["scene"].get<std::string>().c_str());
  std::printf("%12s %12s %10s %10s %10s %8s %8s  %s\n", "alpha1 [J]", "gamma [N/m]", "+- [N/m]",
              "R [mm]", "shape_err", "steps", "wall [s]", "termination");
  for (const auto& p : j["points"])
    std::printf("%12.4g %12.5g %10.2g %10.4f %10.4f %8ld %8.1f  %s\n", num(p["alpha1"]),
                num(p["gamma"]), num(p["gamma_std"]), num(p["radius"]) * 1e3, num(p["shape_error"]),
                p["steps"].get<long>(), num(p["wall_s"]),
                p["termination"].get<std::string>().c_str());
  const json& f = j["fit"];
  std::printf(
      "fit gamma = k alpha1 + b:  k = %.5g 1/m (+- %.2g)  b = %.5g N/m (+- %.2g)  R^2 = %.5f\n",
      num(f["slope"]), num(f["slope_stderr"]), num(f["intercept"]), num(f["intercept_stderr"]),
      num(f["r2"]));
  if (j.contains("target_gamma")) {
    const double target = num(j["target_gamma"]);
    if (j["alpha1_for_target"].is_number())
      std::printf("alpha1 for gamma = %.4g N/m: %.5g J (linear fit)\n", target,
                  num(j["alpha1_for_target"]));
    else
      std::printf("alpha1 for gamma = %.4g N/m: none (flat fit)\n", target);
    if (j["alpha1_for_target_interp"].is_number())
      std::printf("alpha1 for gamma = %.4g N/m: %.5g J (between measured points)\n", target,
                  num(j["alpha1_for_target_interp"]));
    else
      std::printf(
          "alpha1 for gamma = %.4g N/m: target outside the measured gammas (or not monotone); "
          "only the linear extrapolation above\n",
          target);
  }
  std::printf("total wall time %.1f s\n", num(j["wall_s"]));
}

void print_theta(const json& j, double L0) {
  std::printf("contact-angle calibration (%s, alpha1 = %.4g J)\n",
              j["scene"].get<std::string>().c_str(), num(j["alpha1"]));
  std::printf("%12s %9s %9s %9s %8s %9s %9s %8s %8s  %s\n", "alpha2 [J]", "theta_s", "left",
              "right", "+-", "rms [L0]", "foot[L0]", "steps", "wall [s]", "termination");
  for (const auto& p : j["points"])
    std::printf("%12.4g %9.2f %9.2f %9.2f %8.2f %9.2f %9.1f %8ld %8.1f  %s\n", num(p["alpha2"]),
                num(p["theta_s"]), num(p["theta_left"]), num(p["theta_right"]), num(p["theta_std"]),
                0.5 * (num(p["rms_left"]) + num(p["rms_right"])) / L0,
                std::max(num(p["foot_left"]), num(p["foot_right"])) / L0, p["steps"].get<long>(),
                num(p["wall_s"]), p["termination"].get<std::string>().c_str());
  const json& f = j["fit"];
  std::printf("fit cos(theta_s) = k alpha2 + b:  k = %.5g 1/J  b = %.5g  R^2 = %.5f\n",
              num(f["slope"]), num(f["intercept"]), num(f["r2"]));
  if (j.contains("target_theta")) {
    const double target = num(j["target_theta"]);
    if (j["alpha2_for_target"].is_number())
      std::printf("alpha2 for theta_s = %.2f deg: %.5g J (line)\n", target,
                  num(j["alpha2_for_target"]));
    if (j["alpha2_for_target_interp"].is_number())
      std::printf("alpha2 for theta_s = %.2f deg: %.5g J (between measured points)\n", target,
                  num(j["alpha2_for_target_interp"]));
    else
      std::printf("alpha2 for theta_s = %.2f deg: outside the measured angles (or not monotone)\n",
                  target);
  }
  std::printf("total wall time %.1f s\n", num(j["wall_s"]));
}

// Runs a calibration study spec against the store; returns its calibration JSON.
json calibration_via_store(const json& spec_json, const std::string& db_path, const Common& c) {
  const auto spec = studies::parse_study_spec(spec_json, "", "dca calibrate");
  Common quiet_json = c;
  quiet_json.json_out = true;
  const json rep = run_study_spec(spec, db_path, false, 0, quiet_json, false);
  if (rep.contains("calibration_error"))
    throw std::runtime_error(rep["calibration_error"].get<std::string>());
  json cal = rep["calibration"];
  cal["db"] = db_path;
  cal["calibration_id"] = rep["calibration_id"];
  cal["study"] = {{"reused", rep["reused"]}, {"ran", rep["ran"]}, {"failed", rep["failed"]}};
  return cal;
}

}  // namespace

int cmd_calibrate_gamma(const std::string& scene_path, std::vector<double> alpha1,
                        const std::vector<std::string>& sets, std::optional<double> target,
                        const std::string& out, const std::string& db_path, const Common& c) {
  if (alpha1.empty()) alpha1 = studies::paper_alpha1_values();
  json j;
  if (!db_path.empty()) {
    json spec = {{"name", "surface_tension"},
                 {"type", "surface_tension"},
                 {"scene", scene_path},
                 {"set", sets_object(sets)},
                 {"vary", {{{"param", "alpha1"}, {"values", alpha1}}}}};
    if (target) spec["target"] = *target;
    j = calibration_via_store(spec, db_path, c);
  } else {
    core::Scene scene = core::load_scene(scene_path, sets);
    if (c.threads) scene.threads = c.threads;
    ProgressPrinter pp(!c.quiet);
    const auto prog = calibration_progress(pp, "alpha1");
    j = studies::to_json(studies::calibrate_surface_tension(scene, alpha1, target, prog));
    pp.done();
  }
  write_out(out, j, true);
  if (c.json_out)
    std::cout << j.dump(2) << "\n";
  else
    print_gamma(j);
  return 0;
}

double alpha1_from_calibration(const std::string& path) {
  return studies::alpha1_from_calibration(core::read_json_file(path), "'" + path + "'");
}

double gamma_from_calibration(const std::string& path, double alpha1) {
  return studies::gamma_from_calibration(core::read_json_file(path), alpha1, "'" + path + "'");
}

int cmd_calibrate_theta(const std::string& scene_path, std::vector<double> alpha2,
                        std::optional<double> alpha1, const std::string& alpha1_from,
                        const std::vector<std::string>& sets, std::optional<double> target,
                        const std::string& out, const std::string& db_path, const Common& c) {
  core::Scene scene = core::load_scene(scene_path, sets);
  if (c.threads) scene.threads = c.threads;
  if (!scene.forces.pair_force) throw std::invalid_argument("the scene has no pair_force");
  if (!alpha1_from.empty()) alpha1 = alpha1_from_calibration(alpha1_from);
  json j;
  if (!db_path.empty()) {
    json set = sets_object(sets);
    json spec = {{"name", "contact_angle"}, {"type", "contact_angle"}, {"scene", scene_path}};
    if (alpha1) {
      set["forces.pair_force.alpha1"] = *alpha1;
    } else {
      // The store's surface-tension calibration, when it has one with a target.
      db::Store store(db_path);
      const auto cal = store.latest_calibration("surface_tension");
      const json r = cal ? json::parse(cal->result_json, nullptr, false) : json();
      if (r.is_object() && r.contains("target_gamma")) {
        spec["use_calibrations"] = {"alpha1"};
        if (!c.quiet)
          std::fprintf(stderr, "dca: alpha1 from the store's surface-tension calibration %lld\n",
                       static_cast<long long>(cal->id));
      } else if (!c.quiet) {
        std::fprintf(stderr,
                     "dca: the store holds no surface-tension calibration with a target; alpha1 "
                     "= %g J from the scene\n",
                     scene.forces.pair_force->strengths.alpha1);
      }
    }
    spec["set"] = set;
    if (alpha2.empty())
      spec["vary"] = {{{"param", "alpha2"},
                       {"values", studies::default_alpha2_fractions()},
                       {"times", "alpha1"}}};
    else
      spec["vary"] = {{{"param", "alpha2"}, {"values", alpha2}}};
    if (target) spec["target"] = *target;
    j = calibration_via_store(spec, db_path, c);
  } else {
    if (alpha1) scene.forces.pair_force->strengths.alpha1 = *alpha1;
    const double a1 = scene.forces.pair_force->strengths.alpha1;
    if (alpha2.empty())
      for (double f : studies::default_alpha2_fractions()) alpha2.push_back(f * a1);
    ProgressPrinter pp(!c.quiet);
    const auto prog = calibration_progress(pp, "alpha2");
    j = studies::to_json(studies::calibrate_contact_angle(scene, alpha2, target, prog));
    pp.done();
  }
  write_out(out, j, false);
  if (c.json_out)
    std::cout << j.dump(2) << "\n";
  else
    print_theta(j, scene.resolution.L0);
  return 0;
}

}  // namespace dca::cli
