// dca fit: power laws of the stored tube runs (studies/tube_fits.hpp).
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/verbs.hpp"
#include "db/store.hpp"
#include "studies/tube_fits.hpp"

using nlohmann::json;

namespace dca::cli {
namespace {

struct FitArgs {
  std::string db, study, form = "plain", space = "linear";
  std::optional<double> eta_star, theta_s_adv, theta_s_rec;
  double ca_min = 1e-4, huber = 0, sigma_floor = 0.8;
};

int cmd_fit(const FitArgs& a, const Common& c) {
  if (!std::filesystem::exists(a.db))
    throw std::invalid_argument("--db: '" + a.db + "' does not exist");
  studies::TubeFitOptions o;
  if (!a.study.empty()) o.study = a.study;
  o.eta_star = a.eta_star;
  o.theta_s_advancing = a.theta_s_adv;
  o.theta_s_receding = a.theta_s_rec;
  if (a.form != "plain" && a.form != "normalised")
    throw std::invalid_argument("--form: '" + a.form + "'; allowed plain, normalised");
  if (a.space != "linear" && a.space != "log")
    throw std::invalid_argument("--space: '" + a.space + "'; allowed linear, log");
  for (const auto& t : {a.theta_s_adv, a.theta_s_rec})
    if (t && !(*t > 0 && *t < 180))
      throw std::invalid_argument("--theta-s-adv/--theta-s-rec: allowed (0, 180) degrees");
  o.fit.form = a.form == "plain" ? calibration::FitForm::plain : calibration::FitForm::normalised;
  o.fit.space = a.space == "linear" ? calibration::FitSpace::linear : calibration::FitSpace::log;
  o.fit.ca_min = a.ca_min;
  o.fit.huber = a.huber;
  o.fit.sigma_floor = a.sigma_floor;
  db::Store store(a.db);
  const auto fits = studies::fit_tube_runs(store, o);
  json out = json::array();
  for (const auto& f : fits) out.push_back(studies::to_json(f));
  if (c.json_out) {
    std::cout << json{{"db", a.db}, {"fits", out}}.dump(2) << "\n";
    return 0;
  }
  std::printf("power law |cos theta_d - cos theta_s|%s = A Ca^B, %s space, Ca >= %g (%s)\n",
              a.form == "normalised" ? " / (1 + cos theta_s)" : "", a.space.c_str(), a.ca_min,
              a.study.empty() ? "all tube runs" : ("study " + a.study).c_str());
  std::printf("%9s %7s %-10s %8s %10s %10s %8s %7s %7s %4s %17s %8s  %s\n", "eta*", "zeta",
              "direction", "theta_s", "A", "+-", "B", "+-", "COR", "n", "Ca range", "paper B",
              "theta_s from");
  auto left_out = [](const studies::TubeFit& f) {
    if (f.skipped_failed.empty() && f.skipped_unmeasured.empty()) return;
    std::string ids;
    for (const auto& [id, why] : f.skipped_failed)
      ids += (ids.empty() ? "" : ", ") + std::to_string(id) + " " + why;
    std::printf("%9s %7s %-10s left out: %zu failed run(s)%s%s%s, %zu without a theta_d\n", "", "",
                f.direction.c_str(), f.skipped_failed.size(), ids.empty() ? "" : " (", ids.c_str(),
                ids.empty() ? "" : ")", f.skipped_unmeasured.size());
  };
  // The group's other levers (slip length, pinning window), after its theta_s source.
  auto levers = [](const studies::TubeFit& f) {
    std::string s;
    for (const auto& [k, v] : f.levers) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "; %s %g", k.c_str(), v);
      s += buf;
    }
    return s;
  };
  for (const auto& f : fits) {
    if (!f.error.empty()) {
      std::printf("%9.4g %7.3g %-10s %8.2f  not fitted: %s%s\n", f.eta_star, f.zeta,
                  f.direction.c_str(), f.theta_s, f.error.c_str(), levers(f).c_str());
      left_out(f);
      continue;
    }
    const auto& p = f.fit;
    char paper[16] = "-";
    if (f.paper_B) std::snprintf(paper, sizeof paper, "%.3f", *f.paper_B);
    std::printf(
        "%9.4g %7.3g %-10s %8.2f %10.4g %10.2g %8.3f %7.3f %7.3f %4zu %8.2g-%-8.2g %8s  %s%s\n",
        f.eta_star, f.zeta, f.direction.c_str(), f.theta_s, p.A, p.A_stderr, p.B, p.B_stderr, p.cor,
        p.n, p.ca_lo, p.ca_hi, paper, f.theta_s_source.c_str(), levers(f).c_str());
    left_out(f);
  }
  std::printf("fits stored in %s (table fits)\n", a.db.c_str());
  return 0;
}

}  // namespace

Verb add_fit(CLI::App& app, Common& c) {
  auto a = std::make_shared<FitArgs>();
  auto* fit = app.add_subcommand(
      "fit",
      "fit |cos theta_d - cos theta_s| = A Ca^B to the stored tube runs, per eta*, zeta, slip "
      "length, pinning window and direction");
  fit->add_option("--db", a->db, "SQLite store")->required();
  fit->add_option("--study", a->study, "only this study's runs (by name; default: all tube runs)");
  fit->add_option("--eta-star", a->eta_star, "only runs at this eta* (Pa s)");
  fit->add_option("--theta-s-adv", a->theta_s_adv,
                  "quasi-static advancing angle, deg (default: the slowest advancing run)");
  fit->add_option("--theta-s-rec", a->theta_s_rec,
                  "quasi-static receding angle, deg (default: the slowest receding run)");
  fit->add_option("--form", a->form, "plain or normalised (divided by 1 + cos theta_s)")
      ->capture_default_str();
  fit->add_option("--space", a->space,
                  "linear (weighted by the angles' standard errors) or log (log-log)")
      ->capture_default_str();
  fit->add_option("--ca-min", a->ca_min,
                  "leave out runs below this Ca (rate-independent; the paper: 1e-4)")
      ->capture_default_str();
  fit->add_option("--sigma-floor", a->sigma_floor,
                  "deg added in quadrature to each run's theta_d standard error (run-to-run "
                  "scatter: README, cut-off ties)")
      ->capture_default_str();
  fit->add_option("--huber", a->huber, "Huber loss scale in residual units (0 = least squares)")
      ->capture_default_str();
  add_common(fit, c);
  return {fit, [a, &c] { return cmd_fit(*a, c); }};
}

}  // namespace dca::cli
