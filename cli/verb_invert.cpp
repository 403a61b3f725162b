// dca invert: the eta* (or slip length) whose predicted theta_d(Ca) best
// matches a lab curve, from the store's power-law fits (a surrogate), with an
// optional verification study run through the study manager.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "calibration/inversion.hpp"
#include "calibration/lab_curve.hpp"
#include "cli/verbs.hpp"
#include "core/forces/interfacial_viscosity.hpp"
#include "core/scene_io/scene_json.hpp"
#include "db/store.hpp"
#include "studies/eta_star_inversion.hpp"
#include "studies/study_spec.hpp"
#include "studies/tube_fits.hpp"

using nlohmann::json;

namespace dca::cli {
namespace {

json finite(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

}  // namespace

int cmd_invert(const InvertArgs& a, const Common& c) {
  const auto t0 = std::chrono::steady_clock::now();
  if (a.param != "eta_star" && a.param != "slip_length")
    throw std::invalid_argument("--param: '" + a.param + "'; allowed eta_star, slip_length");
  if (a.direction != "advancing" && a.direction != "receding")
    throw std::invalid_argument("--direction: '" + a.direction + "'; allowed advancing, receding");
  if (!std::filesystem::exists(a.db))
    throw std::invalid_argument("--db: '" + a.db +
                                "' does not exist (run dca study and dca fit first)");
  auto lab = calibration::read_lab_curve(a.target, a.eta, a.gamma);
  // A direction column selects its rows; without one every row is taken as --direction.
  std::vector<calibration::LabPoint> use;
  for (const auto& p : lab)
    if (p.direction.empty() || p.direction == a.direction) use.push_back(p);
  if (use.empty())
    throw std::invalid_argument("--target: no " + a.direction + " rows in '" + a.target + "'");

  db::Store store(a.db);
  const std::optional<std::string> study = a.study.empty() ? std::nullopt : std::optional(a.study);
  const auto nodes = studies::surrogate_nodes(store, a.direction, study);
  if (nodes.size() < 2)
    throw std::invalid_argument("the store holds " + std::to_string(nodes.size()) + " " +
                                a.direction +
                                " power-law fit(s) at distinct eta*; the surrogate needs 2: run a "
                                "sweep over eta* and dca fit first");
  const auto model = [&](double ca, double e) {
    return studies::surrogate_theta(nodes, ca, e, a.direction);
  };
  const auto inv =
      calibration::invert_eta_star(use, model, nodes.front().eta_star, nodes.back().eta_star);
  const auto& n0 = nodes.front();
  auto slip = [&](double e) {
    return core::InterfacialViscosity::slip_from_eta_star(n0.eta, n0.L0, e, n0.area_over_L0);
  };
  json j = {{"eta_star", inv.eta_star},
            {"slip_length", finite(slip(inv.eta_star))},
            {"interval",
             {{"eta_star", {inv.lo, inv.hi}},
              {"slip_length", {finite(slip(inv.hi)), finite(slip(inv.lo))}}}},
            {"misfit", inv.misfit},
            {"misfit_units", use.front().sigma > 0 ? "chi^2 / n (lab sigmas)" : "deg^2 (mean)"},
            {"at_bound", inv.at_bound},
            {"direction", a.direction},
            {"points", use.size()},
            {"method", inv.method},
            {"evaluations", inv.evaluations},
            {"simulations", 0},
            {"slip_from", {{"eta", n0.eta}, {"L0", n0.L0}, {"equation", "Bao et al. Eq. 18"}}}};
  json fits = json::array();
  for (const auto& n : nodes)
    fits.push_back({{"eta_star", n.eta_star},
                    {"A", n.A},
                    {"B", n.B},
                    {"theta_s", n.theta_s},
                    {"fit_id", n.fit_id}});
  j["surrogate"] = {{"fits", fits}, {"eta_star_range", {n0.eta_star, nodes.back().eta_star}}};

  if (!a.verify.empty()) {
    // The verification: the given sweep at the best eta* and the lab's
    // direction, through the study manager (cached, stored), then fitted.
    json spec = core::read_json_file(a.verify);
    if (!spec.is_object() || !spec.contains("vary"))
      throw std::invalid_argument("--verify: '" + a.verify + "' is not a sweep spec with /vary");
    json vary = json::array();
    for (const auto& ax : spec["vary"]) {
      const std::string p = studies::expand_param(ax.value("param", ""));
      if (p == "forces.interfacial_viscosity.eta_star" || p == "substrate.direction" ||
          p == "forces.interfacial_viscosity.slip_length")
        continue;
      vary.push_back(ax);
    }
    vary.push_back({{"param", "eta_star"}, {"values", {inv.eta_star}}});
    vary.push_back({{"param", "direction"}, {"values", {a.direction}}});
    spec["vary"] = vary;
    char name[96];
    std::snprintf(name, sizeof name, "%s_verify_%s_%.6g",
                  spec.value("name", std::string("study")).c_str(), a.direction.c_str(),
                  inv.eta_star);
    spec["name"] = name;
    const auto vs =
        studies::parse_study_spec(spec, std::filesystem::path(a.verify).parent_path().string(),
                                  "--verify '" + a.verify + "'");
    Common quiet = c;
    quiet.json_out = true;
    const json rep = run_study_spec(vs, a.db, false, 0, quiet, false);
    j["simulations"] = rep["ran"];
    studies::TubeFitOptions fo;
    fo.study = std::string(name);
    // theta_s of the surrogate at the best eta* (its rate-independent limit).
    fo.theta_s_advancing = fo.theta_s_receding = model(1e-12, inv.eta_star);
    fo.fit.ca_min = nodes.front().ca_min;
    const auto vf = studies::fit_tube_runs(store, fo);
    json ver = {{"study", name}, {"ran", rep["ran"]}, {"reused", rep["reused"]}};
    if (vf.size() == 1 && vf[0].error.empty()) {
      std::vector<studies::FitNode> one{{inv.eta_star, vf[0].fit.A, vf[0].fit.B, vf[0].theta_s,
                                         vf[0].fit.ca_min, false, vf[0].fit_id}};
      const auto vm = [&](double ca, double e) {
        return studies::surrogate_theta(one, ca, e, a.direction);
      };
      ver["misfit"] = calibration::curve_misfit(use, vm, inv.eta_star);
      ver["A"] = vf[0].fit.A;
      ver["B"] = vf[0].fit.B;
      ver["fit_id"] = vf[0].fit_id;
    } else {
      ver["misfit"] = nullptr;
      ver["error"] = vf.empty() ? "no runs" : vf[0].error;
    }
    j["verification"] = ver;
  }
  j["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (c.json_out) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf("inversion of %s (%zu %s points) against %zu stored fits, eta* in [%g, %g] Pa s\n",
              a.target.c_str(), use.size(), a.direction.c_str(), nodes.size(), n0.eta_star,
              nodes.back().eta_star);
  std::printf("eta*        = %.5g Pa s   interval [%.4g, %.4g]%s\n", inv.eta_star, inv.lo, inv.hi,
              inv.at_bound ? "   (at a bound of the stored eta*: widen the sweep)" : "");
  std::printf("slip length = %.4g m (Eq. 18 with eta = %g Pa s, L0 = %g m)\n", slip(inv.eta_star),
              n0.eta, n0.L0);
  std::printf("misfit      = %.4g %s (surrogate)\n", inv.misfit,
              j["misfit_units"].get<std::string>().c_str());
  if (j.contains("verification")) {
    const json& v = j["verification"];
    if (v["misfit"].is_number())
      std::printf("verification: %s, %d run(s) ran, misfit %.4g\n",
                  v["study"].get<std::string>().c_str(), v["ran"].get<int>(),
                  v["misfit"].get<double>());
    else
      std::printf("verification: %s: %s\n", v["study"].get<std::string>().c_str(),
                  v["error"].get<std::string>().c_str());
  }
  std::printf("%d model evaluations (%s), %.1f s\n", inv.evaluations, inv.method.c_str(),
              j["wall_s"].get<double>());
  return 0;
}

}  // namespace dca::cli
