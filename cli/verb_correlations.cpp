// dca correlations: theta_d of the empirical dynamic-angle correlations
// (Jiang, Bracke, Seebergh-Berg, Cox-Voinov) at a static angle over a Ca range.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "calibration/correlations.hpp"
#include "cli/verbs.hpp"

using nlohmann::json;

namespace dca::cli {
namespace {

struct CorrelationArgs {
  double theta_s = 0, cox_ln = 10;
  std::string range = "1e-5:1e-1";
  int points = 9;
};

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

}  // namespace

Verb add_correlations(CLI::App& app, Common& c) {
  auto a = std::make_shared<CorrelationArgs>();
  auto* corr = app.add_subcommand(
      "correlations", "theta_d from the Jiang, Bracke, Seebergh-Berg and Cox-Voinov correlations");
  corr->add_option("--theta-s", a->theta_s, "static angle, degrees")->required();
  corr->add_option("--ca", a->range, "Ca range LO:HI (log-spaced)")->capture_default_str();
  corr->add_option("--points", a->points, "number of Ca values")->capture_default_str();
  corr->add_option("--cox-ln", a->cox_ln, "ln(L/Ls) of the Cox-Voinov law")->capture_default_str();
  add_common(corr, c);
  return {corr,
          [a, &c] { return cmd_correlations(a->theta_s, a->range, a->points, a->cox_ln, c); }};
}

}  // namespace dca::cli
