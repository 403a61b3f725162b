// dca fit: power laws of the stored tube runs. dca correlations: the empirical
// dynamic-angle correlations at a static angle over a Ca range.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "calibration/correlations.hpp"
#include "cli/verbs.hpp"
#include "db/store.hpp"
#include "studies/tube_fits.hpp"

using nlohmann::json;

namespace dca::cli {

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
  std::printf("%9s %-10s %8s %10s %10s %8s %7s %7s %4s %17s %8s  %s\n", "eta*", "direction",
              "theta_s", "A", "+-", "B", "+-", "COR", "n", "Ca range", "paper B", "theta_s from");
  auto left_out = [](const studies::TubeFit& f) {
    if (f.skipped_failed.empty() && f.skipped_unmeasured.empty()) return;
    std::string ids;
    for (const auto& [id, why] : f.skipped_failed)
      ids += (ids.empty() ? "" : ", ") + std::to_string(id) + " " + why;
    std::printf("%9s %-10s left out: %zu failed run(s)%s%s%s, %zu without a theta_d\n", "",
                f.direction.c_str(), f.skipped_failed.size(), ids.empty() ? "" : " (", ids.c_str(),
                ids.empty() ? "" : ")", f.skipped_unmeasured.size());
  };
  for (const auto& f : fits) {
    if (!f.error.empty()) {
      std::printf("%9.4g %-10s %8.2f  not fitted: %s\n", f.eta_star, f.direction.c_str(), f.theta_s,
                  f.error.c_str());
      left_out(f);
      continue;
    }
    const auto& p = f.fit;
    char paper[16] = "-";
    if (f.paper_B) std::snprintf(paper, sizeof paper, "%.3f", *f.paper_B);
    std::printf("%9.4g %-10s %8.2f %10.4g %10.2g %8.3f %7.3f %7.3f %4zu %8.2g-%-8.2g %8s  %s\n",
                f.eta_star, f.direction.c_str(), f.theta_s, p.A, p.A_stderr, p.B, p.B_stderr, p.cor,
                p.n, p.ca_lo, p.ca_hi, paper, f.theta_s_source.c_str());
    left_out(f);
  }
  std::printf("fits stored in %s (table fits)\n", a.db.c_str());
  return 0;
}

int cmd_correlations(double theta_s, const std::string& range, int points, double cox_ln,
                     const Common& c) {
  if (!(theta_s > 0 && theta_s < 180))
    throw std::invalid_argument("--theta-s: allowed (0, 180) degrees");
  const auto colon = range.find(':');
  double lo = 0, hi = 0;
  try {
    if (colon == std::string::npos) throw std::invalid_argument("");
    lo = std::stod(range.substr(0, colon));
    hi = std::stod(range.substr(colon + 1));
  } catch (const std::exception&) {
    throw std::invalid_argument("--ca: '" + range + "' is not LO:HI (e.g. 1e-5:1e-1)");
  }
  if (!(lo > 0 && hi > lo && std::isfinite(hi)))
    throw std::invalid_argument("--ca: need 0 < LO < HI");
  if (points < 2 || points > 10000) throw std::invalid_argument("--points: allowed [2, 10000]");
  auto deg = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  json rows = json::array();
  if (!c.json_out)
    std::printf(
        "theta_d (deg) for theta_s = %g deg, advancing; Cox-Voinov with ln(L/Ls) = %g\n"
        "%10s %8s %8s %14s %10s\n",
        theta_s, cox_ln, "Ca", "jiang", "bracke", "seebergh_berg", "cox_voinov");
  for (int k = 0; k < points; ++k) {
    const double ca = lo * std::pow(hi / lo, k / double(points - 1));
    const double j = calibration::jiang_1979(ca, theta_s),
                 b = calibration::bracke_1989(ca, theta_s),
                 s = calibration::seebergh_berg_1992(ca, theta_s),
                 v = calibration::cox_voinov(ca, theta_s, cox_ln);
    rows.push_back({{"ca", ca},
                    {"jiang", deg(j)},
                    {"bracke", deg(b)},
                    {"seebergh_berg", deg(s)},
                    {"cox_voinov", deg(v)}});
    if (!c.json_out) std::printf("%10.3g %8.2f %8.2f %14.2f %10.2f\n", ca, j, b, s, v);
  }
  if (c.json_out) std::cout << rows.dump(2) << "\n";
  return 0;
}

}  // namespace dca::cli
