// dca invert: the eta* (or slip length) whose predicted theta_d(Ca) best
// matches a lab curve, from the store's power-law fits (a surrogate), with an
// optional verification study run through the study manager.
#include <algorithm>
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
  if (a.refine > 0 && a.verify.empty())
    throw std::invalid_argument(
        "--refine: needs --verify SPEC, the sweep over Ca that each new eta* is simulated with");
  if (a.refine < 0 || a.refine > 20)
    throw std::invalid_argument("--refine: " + std::to_string(a.refine) +
                                "; allowed 0 .. 20 simulated eta*");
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
  const double eta_hi = a.eta_star_max ? *a.eta_star_max : 2 * nodes.back().eta_star;
  if (!(eta_hi >= nodes.back().eta_star) || !std::isfinite(eta_hi))
    throw std::invalid_argument("--eta-star-max: must be >= the largest fitted eta* (" +
                                std::to_string(nodes.back().eta_star) + " Pa s) and finite");

  // One sweep of the --verify spec at eta* = e in the lab's direction, through
  // the study manager (cached, stored), fitted with the stored fits' options.
  int ran_total = 0;
  Common quiet = c;
  quiet.json_out = true;
  json sweeps = json::array();
  const auto sweep_at = [&](double e, const std::string& role,
                            std::string& error) -> std::optional<studies::FitNode> {
    json spec = core::read_json_file(a.verify);
    if (!spec.is_object() || !spec.contains("vary") || !spec["vary"].is_array())
      throw std::invalid_argument("--verify: '" + a.verify + "' is not a sweep spec with /vary");
    json vary = json::array();
    for (const auto& ax : spec["vary"]) {
      const std::string p = studies::expand_param(ax.value("param", ""));
      if (p == "forces.interfacial_viscosity.eta_star" || p == "substrate.direction" ||
          p == "forces.interfacial_viscosity.slip_length")
        continue;
      vary.push_back(ax);
    }
    vary.push_back({{"param", "eta_star"}, {"values", {e}}});
    vary.push_back({{"param", "direction"}, {"values", {a.direction}}});
    spec["vary"] = vary;
    char name[128];
    std::snprintf(name, sizeof name, "%s_%s_%s_%.6g",
                  spec.value("name", std::string("study")).c_str(), role.c_str(),
                  a.direction.c_str(), e);
    spec["name"] = name;
    const auto vs =
        studies::parse_study_spec(spec, std::filesystem::path(a.verify).parent_path().string(),
                                  "--verify '" + a.verify + "'");
    if (!c.quiet) std::fprintf(stderr, "%s: sweep at eta* = %g Pa s (%s)\n", role.c_str(), e, name);
    const json rep = run_study_spec(vs, a.db, false, 0, quiet, false);
    ran_total += rep["ran"].get<int>();
    studies::TubeFitOptions fo;
    fo.study = std::string(name);
    // theta_s of the surrogate at e (its rate-independent limit; the nearest
    // fitted eta* outside their range), and the stored fits' options.
    const double ec = std::clamp(e, nodes.front().eta_star, nodes.back().eta_star);
    fo.theta_s_advancing = fo.theta_s_receding =
        studies::surrogate_theta(nodes, 1e-300, ec, a.direction);
    fo.fit = nodes.front().options;
    const auto vf = studies::fit_tube_runs(store, fo);
    json rec = {{"role", role},      {"study", name},           {"eta_star", e},
                {"ran", rep["ran"]}, {"reused", rep["reused"]}, {"failed", rep["failed"]}};
    std::optional<studies::FitNode> node;
    if (vf.size() == 1 && vf[0].error.empty()) {
      node = studies::FitNode{e,
                              vf[0].fit.A,
                              vf[0].fit.B,
                              vf[0].theta_s,
                              vf[0].fit.ca_min,
                              nodes.front().normalised,
                              vf[0].fit_id};
      node->options = fo.fit;
      node->study = name;
      if (!vf[0].run_ids.empty()) studies::set_eq18_from_run(store, vf[0].run_ids.front(), *node);
      rec.update({{"A", node->A}, {"B", node->B}, {"fit_id", node->fit_id}});
    } else {
      error = vf.empty() ? "no runs with an angle" : vf[0].error;
      rec["error"] = error;
    }
    sweeps.push_back(rec);
    return node;
  };

  studies::RefineOptions ro;
  ro.max_simulations = a.refine;
  ro.eta_lo = 0;
  ro.eta_hi = eta_hi;
  const auto ref = studies::refine_inversion(
      use, nodes, a.direction,
      [&](double e, std::string& err) { return sweep_at(e, "refine", err); }, ro);
  const auto& inv = ref.inv;
  const auto& n0 = ref.nodes.front();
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
            {"slip_from", {{"eta", n0.eta}, {"L0", n0.L0}, {"equation", "Bao et al. Eq. 18"}}}};
  json fits = json::array();
  for (const auto& n : ref.nodes)
    fits.push_back({{"eta_star", n.eta_star},
                    {"A", n.A},
                    {"B", n.B},
                    {"theta_s", n.theta_s},
                    {"fit_id", n.fit_id},
                    {"study", n.study}});
  j["surrogate"] = {
      {"fits", fits},
      {"eta_star_range", {n0.eta_star, ref.nodes.back().eta_star}},
      {"interpolation", "ln A, B, theta_s: monotone cubic (Fritsch-Carlson) in eta*"}};
  json steps = json::array();
  for (const auto& st : ref.steps)
    steps.push_back({{"eta_star", st.eta_star},
                     {"reason", st.reason},
                     {"predicted_misfit", st.predicted_misfit},
                     {"simulated_misfit", finite(st.simulated_misfit)},
                     {"best_after", st.best_after},
                     {"misfit_after", st.misfit_after}});
  j["refinement"] = {{"max_simulations", a.refine},
                     {"eta_star_bounds", {ro.eta_lo, ro.eta_hi}},
                     {"steps", steps},
                     {"stop_reason", ref.stop_reason}};

  if (!a.verify.empty()) {
    // The verification: a simulated sweep at the best eta*, its own fit's
    // misfit beside the surrogate's. Refinement that ended on a simulated
    // eta* has it already.
    json ver;
    if (ref.node_at_best) {
      ver = {{"study", ref.node_at_best->study},
             {"eta_star", ref.node_at_best->eta_star},
             {"misfit", ref.node_at_best_misfit},
             {"A", ref.node_at_best->A},
             {"B", ref.node_at_best->B},
             {"fit_id", ref.node_at_best->fit_id},
             {"ran", 0},
             {"from", "a simulated eta* at the best (no new run)"}};
    } else {
      std::string err;
      const auto vn = sweep_at(inv.eta_star, "verify", err);
      ver = sweeps.back();
      ver["misfit"] = vn ? json(studies::node_misfit(use, *vn, a.direction)) : json(nullptr);
    }
    j["verification"] = ver;
  }
  j["sweeps"] = sweeps;
  j["simulations"] = ran_total;
  j["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // Stored in the fits table (kind "inversion") with what a report draws:
  // the lab points, the surrogate's curve at the best eta* and the misfit
  // profile over the fitted range; linked to the runs of the fits it used.
  {
    json rec_j = j;
    rec_j["target"] = a.target;
    if (study) rec_j["study"] = *study;
    json labj = json::array();
    double ca_lo = use.front().ca, ca_hi = use.front().ca;
    for (const auto& p : use) {
      labj.push_back({{"ca", p.ca}, {"theta_d", p.theta_d}, {"sigma", p.sigma}});
      ca_lo = std::min(ca_lo, p.ca);
      ca_hi = std::max(ca_hi, p.ca);
    }
    rec_j["lab"] = labj;
    const auto final_model = [&](double ca, double e) {
      return studies::surrogate_theta(ref.nodes, ca, e, a.direction);
    };
    json cca = json::array(), cth = json::array();
    for (int k = 0; k < 60; ++k) {
      const double ca = ca_hi > ca_lo ? ca_lo * std::pow(ca_hi / ca_lo, k / 59.0) : ca_lo;
      cca.push_back(ca);
      cth.push_back(finite(final_model(ca, inv.eta_star)));
    }
    rec_j["curve"] = {{"ca", cca}, {"theta_d", cth}};
    json pe = json::array(), pm = json::array();
    const double e0 = ref.nodes.front().eta_star, e1 = ref.nodes.back().eta_star;
    for (int k = 0; k < 81; ++k) {
      const double e = e0 + (e1 - e0) * k / 80.0;
      pe.push_back(e);
      pm.push_back(finite(calibration::curve_misfit(use, final_model, e)));
    }
    rec_j["profile"] = {{"eta_star", pe}, {"misfit", pm}};
    db::ResultRecord rec;
    rec.kind = "inversion";
    if (study)
      if (const auto s = store.study(*study)) rec.study_id = s->id;
    rec.result_json = rec_j.dump();
    std::vector<std::int64_t> node_ids;
    for (const auto& n : ref.nodes) node_ids.push_back(n.fit_id);
    for (const auto& f : store.fits())
      if (std::find(node_ids.begin(), node_ids.end(), f.id) != node_ids.end())
        rec.run_ids.insert(rec.run_ids.end(), f.run_ids.begin(), f.run_ids.end());
    std::sort(rec.run_ids.begin(), rec.run_ids.end());
    rec.run_ids.erase(std::unique(rec.run_ids.begin(), rec.run_ids.end()), rec.run_ids.end());
    j["fit_id"] = store.store_fit(rec);
  }
  if (c.json_out) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf("inversion of %s (%zu %s points) against %zu fits, eta* in [%g, %g] Pa s\n",
              a.target.c_str(), use.size(), a.direction.c_str(), ref.nodes.size(), n0.eta_star,
              ref.nodes.back().eta_star);
  for (const auto& st : ref.steps)
    std::printf("refined at eta* = %.5g (%s): misfit %.4g simulated, %.4g predicted\n", st.eta_star,
                st.reason.c_str(), st.simulated_misfit, st.predicted_misfit);
  if (a.refine > 0) std::printf("refinement stopped: %s\n", ref.stop_reason.c_str());
  std::printf("eta*        = %.5g Pa s   interval [%.4g, %.4g]%s\n", inv.eta_star, inv.lo, inv.hi,
              inv.at_bound ? "   (at a bound of the stored eta*: widen the sweep)" : "");
  std::printf("slip length = %.4g m (Eq. 18 with eta = %g Pa s, L0 = %g m)\n", slip(inv.eta_star),
              n0.eta, n0.L0);
  std::printf("misfit      = %.4g %s (surrogate)\n", inv.misfit,
              j["misfit_units"].get<std::string>().c_str());
  if (j.contains("verification")) {
    const json& v = j["verification"];
    if (v["misfit"].is_number())
      std::printf("verification: %s, %d run(s) ran, misfit %.4g (surrogate %.4g)\n",
                  v["study"].get<std::string>().c_str(), v["ran"].get<int>(),
                  v["misfit"].get<double>(), inv.misfit);
    else
      std::printf("verification: %s: %s\n", v["study"].get<std::string>().c_str(),
                  v["error"].get<std::string>().c_str());
  }
  std::printf("%d model evaluations (%s), %d simulation(s), %.1f s\n", inv.evaluations,
              inv.method.c_str(), ran_total, j["wall_s"].get<double>());
  return 0;
}

}  // namespace dca::cli
