#include "studies/calibration_json.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/version.hpp"

using nlohmann::json;

namespace dca::studies {
namespace {
json num(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}
json opt(const std::optional<double>& v) {
  return v ? json(*v) : json(nullptr);
}
}  // namespace

json to_json(const SurfaceTensionResult& res) {
  json pts = json::array();
  for (const auto& p : res.points)
    pts.push_back({{"alpha1", p.alpha1},
                   {"gamma", num(p.gamma)},
                   {"gamma_std", num(p.gamma_std)},
                   {"radius", num(p.radius)},
                   {"pressure_bulk", num(p.pressure_bulk)},
                   {"shape_error", num(p.shape_error)},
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
  j["engine"] = {{"version", core::version()}, {"git_hash", core::git_hash()}};
  if (res.target_gamma) {
    j["target_gamma"] = *res.target_gamma;
    j["alpha1_for_target"] = opt(res.alpha1_for_target);
    j["alpha1_for_target_interp"] = opt(res.alpha1_for_target_interp);
  }
  return j;
}

json to_json(const ContactAngleResult& res) {
  json pts = json::array();
  for (const auto& p : res.points)
    pts.push_back({{"alpha2", p.alpha2},
                   {"theta_s", num(p.theta_s)},
                   {"theta_std", num(p.theta_std)},
                   {"theta_local", num(p.theta_local)},
                   {"theta_cap", num(p.theta_cap)},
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
            {"geometry", res.geometry},
            {"alpha1", res.alpha1},
            {"points", pts},
            {"fit",
             {{"model", "cos(theta_s) = slope * alpha2 + intercept"},
              {"slope", res.fit.slope},
              {"intercept", res.fit.intercept},
              {"r2", res.fit.r2}}},
            {"wall_s", res.wall_s}};
  j["engine"] = {{"version", core::version()}, {"git_hash", core::git_hash()}};
  if (res.target_theta) {
    j["target_theta"] = *res.target_theta;
    j["alpha2_for_target"] = opt(res.alpha2_for_target);
    j["alpha2_for_target_interp"] = opt(res.alpha2_for_target_interp);
  }
  return j;
}

namespace {
double first_number(const json& j, const char* a, const char* b, const std::string& where,
                    const std::string& hint) {
  for (const char* key : {a, b})
    if (j.is_object() && j.contains(key) && j[key].is_number()) return j[key].get<double>();
  throw std::invalid_argument(where + " holds no " + a + ": " + hint);
}
}  // namespace

double alpha1_from_calibration(const json& j, const std::string& where) {
  return first_number(j, "alpha1_for_target_interp", "alpha1_for_target", where,
                      "run dca calibrate surface-tension with --target-gamma first");
}

double alpha2_from_calibration(const json& j, const std::string& where) {
  return first_number(j, "alpha2_for_target_interp", "alpha2_for_target", where,
                      "run dca calibrate contact-angle with --target-theta first");
}

double theta_s_from_calibration(const json& j, const std::string& where) {
  return first_number(j, "target_theta", "target_theta", where,
                      "run dca calibrate contact-angle with --target-theta first");
}

double gamma_from_calibration(const json& j, double alpha1, const std::string& where) {
  if (!j.is_object() || !j.contains("points") || !j["points"].is_array() || j["points"].size() < 2)
    throw std::invalid_argument(where +
                                " holds no calibration points: use the result of dca calibrate "
                                "surface-tension");
  std::vector<std::pair<double, double>> pts;
  for (const auto& p : j["points"]) {
    if (!p.contains("alpha1") || !p.contains("gamma") || !p["alpha1"].is_number())
      throw std::invalid_argument(where + ": a point lacks a numeric alpha1");
    if (p["gamma"].is_number())
      pts.emplace_back(p["alpha1"].get<double>(), p["gamma"].get<double>());
  }
  std::sort(pts.begin(), pts.end());
  for (std::size_t k = 0; k + 1 < pts.size(); ++k)
    if (alpha1 >= pts[k].first && alpha1 <= pts[k + 1].first) {
      const double f = (alpha1 - pts[k].first) / (pts[k + 1].first - pts[k].first);
      return pts[k].second + f * (pts[k + 1].second - pts[k].second);
    }
  char buf[200];
  std::snprintf(buf, sizeof buf, "alpha1 = %g J is outside the calibrated range [%g, %g] J", alpha1,
                pts.empty() ? NAN : pts.front().first, pts.empty() ? NAN : pts.back().first);
  throw std::invalid_argument(where + ": " + buf);
}

}  // namespace dca::studies
