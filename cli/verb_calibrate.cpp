// dca calibrate surface-tension: alpha1 -> gamma with the free droplet.
// dca calibrate contact-angle: alpha2 -> theta_s with the sessile droplet.
// Both run the calibration study's runs (studies/calibration_study.hpp); with
// --db in the store, so that runs are reused by hash and the calibration is
// stored for later steps (contact-angle reads alpha1 from it).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/study_display.hpp"
#include "cli/verbs.hpp"
#include "core/scene_io/scene_json.hpp"
#include "db/store.hpp"
#include "studies/calibration_json.hpp"
#include "studies/calibration_study.hpp"

using nlohmann::json;

namespace dca::cli {
namespace {

double num(const json& v) {
  return v.is_number() ? v.get<double>() : NAN;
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
  std::printf("contact-angle calibration (%s, %s, alpha1 = %.4g J)\n",
              j["scene"].get<std::string>().c_str(),
              j.value("geometry", "sessile") == "tube" ? "tube at rest" : "sessile drop",
              num(j["alpha1"]));
  // theta_s is the macroscopic angle, cap its check; on the drop L / R are the
  // near-wall fits, in the tube the macroscopic circle's angle at each wall.
  const bool tube = j.value("geometry", "sessile") == "tube";
  std::printf("%12s %9s %8s %9s %9s %8s %9s %9s %8s %8s  %s\n", "alpha2 [J]", "theta_s", "+-",
              "cap", tube ? "wall L" : "local L", tube ? "wall R" : "local R", "rms [L0]",
              "foot[L0]", "steps", "wall [s]", "termination");
  for (const auto& p : j["points"])
    std::printf("%12.4g %9.2f %8.2f %9.2f %9.2f %8.2f %9.2f %9.1f %8ld %8.1f  %s\n",
                num(p["alpha2"]), num(p["theta_s"]), num(p["theta_std"]),
                num(p.value("theta_cap", json())), num(p["theta_left"]), num(p["theta_right"]),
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

double alpha1_from_calibration(const std::string& path) {
  return studies::alpha1_from_calibration(core::read_json_file(path), "'" + path + "'");
}

struct CalibrateArgs {
  std::string scene, out, db, alpha1_from;
  std::string geometry = "sessile";  // contact-angle: the sessile drop or the tube at rest
  bool quick = false;
  std::vector<double> values;  // alpha1 or alpha2
  std::vector<std::string> sets;
  std::optional<double> alpha1, target;
};

// The scene file: --scene, or the default (quick) one of the calibration.
std::string scene_file(const CalibrateArgs& a, const char* full, const char* quick) {
  if (a.scene.empty())
    return std::string(DCA_SOURCE_DIR) + "/scenes/" + (a.quick ? quick : full) + ".json";
  if (a.quick) throw std::invalid_argument("--quick and --scene exclude each other");
  return a.scene;
}

// Runs the request against the store of --db (as a study), or without one.
json calibrate(const studies::CalibrationRequest& req, const CalibrateArgs& a, const Common& c) {
  const auto progress = study_progress(studies::to_string(req.type), !c.quiet, a.db);
  if (a.db.empty()) {
    const json j = studies::run_calibration(req, nullptr, progress);
    end_progress_line(!c.quiet);
    return j;
  }
  db::Store store = open_store(a.db);
  json j = studies::run_calibration(
      req, &store, progress, [&c](const studies::StudyOutcome& o) { study_finished(o, !c.quiet); });
  j["db"] = a.db;
  return j;
}

int cmd_calibrate_gamma(const CalibrateArgs& a, const Common& c) {
  studies::CalibrationRequest req;
  req.type = studies::StudyType::surface_tension;
  req.scene_path = scene_file(a, "free_droplet", "free_droplet_quick");
  req.sets = a.sets;
  req.values = a.values;
  req.target = a.target;
  req.threads = static_cast<int>(c.threads);
  const json j = calibrate(req, a, c);
  write_out(a.out, j, true);
  if (c.json_out)
    std::cout << j.dump(2) << "\n";
  else
    print_gamma(j);
  return 0;
}

int cmd_calibrate_theta(const CalibrateArgs& a, const Common& c) {
  if (a.alpha1 && !a.alpha1_from.empty())
    throw std::invalid_argument("--alpha1 and --alpha1-from exclude each other");
  studies::CalibrationRequest req;
  req.type = studies::StudyType::contact_angle;
  if (a.geometry == "tube") {
    if (a.quick)
      throw std::invalid_argument("--quick is the small sessile drop; not with --geometry tube");
    // The tube's meniscus at rest: the substrate never moves, 30 ms settle it.
    req.scene_path = scene_file(a, "capillary_tube", "capillary_tube");
    req.sets = {"substrate.speed=0", "time.t_max=0.03"};
  } else {
    req.scene_path = scene_file(a, "sessile_droplet", "sessile_droplet_quick");
  }
  req.sets.insert(req.sets.end(), a.sets.begin(), a.sets.end());
  req.values = a.values;
  req.alpha1 = a.alpha1;
  req.target = a.target;
  req.threads = static_cast<int>(c.threads);
  const core::Scene scene = studies::calibration_scene(req);
  if (!a.alpha1_from.empty()) req.alpha1 = alpha1_from_calibration(a.alpha1_from);
  if (!a.db.empty() && !req.alpha1 && !c.quiet) {
    db::Store store = open_store(a.db);
    if (const auto cal = studies::alpha1_calibration(store))
      std::fprintf(stderr, "dca: alpha1 from the store's surface-tension calibration %lld\n",
                   static_cast<long long>(cal->id));
    else
      std::fprintf(stderr,
                   "dca: the store holds no surface-tension calibration with a target; alpha1 "
                   "= %g J from the scene\n",
                   scene.forces.pair_force->strengths.alpha1);
  }
  const json j = calibrate(req, a, c);
  write_out(a.out, j, false);
  if (c.json_out)
    std::cout << j.dump(2) << "\n";
  else
    print_theta(j, scene.resolution.L0);
  return 0;
}

void add_surface_tension(CLI::App* cal, CalibrateArgs& a, Common& c) {
  auto* st = cal->add_subcommand("surface-tension",
                                 "alpha1 -> gamma with the free droplet (Young-Laplace)");
  st->add_option("--scene", a.scene, "free-droplet scene (default scenes/free_droplet.json)")
      ->check(CLI::ExistingFile);
  st->add_flag("--quick", a.quick,
               "coarser droplet (30 x 30 particles, scenes/free_droplet_quick.json)");
  st->add_option("--alpha1", a.values,
                 "alpha1 values in J (default: the paper's 7 from 2e-5 to 5.5e-4)")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  st->add_option("--target-gamma", a.target, "report the alpha1 that gives this gamma (N/m)")
      ->check(CLI::PositiveNumber);
  st->add_option("--set", a.sets, "override a scene value: key.path=value (repeatable)");
  st->add_option("--out", a.out, "also write the points and fit to this file (.csv or .json)");
  st->add_option("--db", a.db,
                 "run as a study in this SQLite store: reuse stored runs, store runs and the "
                 "calibration");
  add_common(st, c);
}

void add_contact_angle(CLI::App* cal, CalibrateArgs& a, Common& c) {
  auto* ca = cal->add_subcommand(
      "contact-angle",
      "alpha2 -> static contact angle with the sessile droplet or the tube at rest");
  ca->add_option("--geometry", a.geometry,
                 "sessile (the drop) or tube (the capillary tube's meniscus at rest, 30 ms); "
                 "stored with the calibration, for use_calibrations alpha2@sessile / alpha2@tube")
      ->check(CLI::IsMember({"sessile", "tube"}));
  ca->add_option("--scene", a.scene,
                 "scene (default scenes/sessile_droplet.json, or scenes/capillary_tube.json with "
                 "--geometry tube)")
      ->check(CLI::ExistingFile);
  ca->add_flag("--quick", a.quick, "small droplet (scenes/sessile_droplet_quick.json)");
  ca->add_option("--alpha2", a.values, "alpha2 values in J (default 0.3 ... 0.9 of alpha1)")
      ->delimiter(',')
      ->check(CLI::NonNegativeNumber);
  ca->add_option("--alpha1", a.alpha1, "alpha1 in J (default: the scene's)")
      ->check(CLI::PositiveNumber);
  ca->add_option("--alpha1-from", a.alpha1_from,
                 "take alpha1 from a surface-tension calibration's --out JSON")
      ->check(CLI::ExistingFile);
  ca->add_option("--target-theta", a.target, "report the alpha2 that gives this angle (deg)")
      ->check(CLI::Range(0.0, 180.0));
  ca->add_option("--set", a.sets, "override a scene value: key.path=value (repeatable)");
  ca->add_option("--out", a.out, "also write the points and fit to this JSON file");
  ca->add_option("--db", a.db,
                 "run as a study in this SQLite store; without --alpha1/--alpha1-from, alpha1 "
                 "comes from the store's surface-tension calibration");
  add_common(ca, c);
}

}  // namespace

double gamma_from_calibration(const std::string& path, double alpha1) {
  return studies::gamma_from_calibration(core::read_json_file(path), alpha1, "'" + path + "'");
}

Verb add_calibrate(CLI::App& app, Common& c) {
  auto* cal =
      app.add_subcommand("calibrate", "calibrate a force parameter against a measured property");
  cal->require_subcommand(1);
  auto st = std::make_shared<CalibrateArgs>(), ca = std::make_shared<CalibrateArgs>();
  add_surface_tension(cal, *st, c);
  add_contact_angle(cal, *ca, c);
  return {cal, [cal, st, ca, &c] {
            return cal->got_subcommand("surface-tension") ? cmd_calibrate_gamma(*st, c)
                                                          : cmd_calibrate_theta(*ca, c);
          }};
}

}  // namespace dca::cli
