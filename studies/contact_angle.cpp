#include "studies/contact_angle.hpp"

#include "core/probes/tube.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace dca::studies {

std::vector<double> default_alpha2_fractions() {
  return {0.3, 0.45, 0.6, 0.7, 0.8, 0.9};
}

ContactAnglePoint contact_angle_point(double alpha2, const core::RunResult& r) {
  ContactAnglePoint p;
  p.alpha2 = alpha2;
  p.termination = core::to_string(r.reason);
  p.steps = r.steps;
  p.t = r.t;
  p.wall_s = r.wall_s;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto get = [&](const char* key) { return r.summary.count(key) ? r.summary.at(key) : nan; };
  p.theta_s = core::is_failure(r.reason) ? nan : get("theta_s");
  p.theta_std = r.summary.count("theta_std") ? get("theta_std") : get("theta_d_std");
  p.theta_left = get("theta_left");
  p.theta_local = get("theta_local");
  p.theta_cap = get("theta_cap");
  p.theta_right = get("theta_right");
  p.rms_left = get("rms_left");
  p.rms_right = get("rms_right");
  p.foot_left = get("foot_left");
  p.foot_right = get("foot_right");
  return p;
}

std::string contact_angle_geometry(const core::Scene& scene) {
  return scene.probe<core::TubeProbeSpec>() ? "tube" : "sessile";
}

ContactAngleResult fit_contact_angle(const std::string& scene, double alpha1,
                                     std::vector<ContactAnglePoint> points,
                                     std::optional<double> target_theta_deg) {
  ContactAngleResult res;
  res.scene = scene;
  res.alpha1 = alpha1;
  res.target_theta = target_theta_deg;
  res.points = std::move(points);
  std::vector<double> xs, ys;
  for (const auto& p : res.points)
    if (std::isfinite(p.theta_s))
      xs.push_back(p.alpha2), ys.push_back(std::cos(p.theta_s * std::numbers::pi / 180.0));
  if (xs.size() < 2)
    throw std::runtime_error("contact-angle calibration: fewer than two runs gave an angle");
  res.fit = calibration::fit_linear(xs, ys);
  if (target_theta_deg) {
    // cos(theta_s) rises with alpha2 (Bao et al. Fig. 4b); a line that does not
    // rise by twice its standard error gives no alpha2 (see fit_surface_tension).
    if (!(res.fit.slope > 2 * res.fit.slope_stderr)) {
      std::ostringstream m;
      m << "contact-angle calibration: cos(theta_s) does not rise with alpha2 over the "
        << xs.size() << " measured points (slope " << res.fit.slope << " +- "
        << res.fit.slope_stderr << " per J), so no alpha2 can be read off for the target "
        << *target_theta_deg << " deg; use a wider alpha2 range or longer runs";
      throw std::runtime_error(m.str());
    }
    const double target_cos = std::cos(*target_theta_deg * std::numbers::pi / 180.0);
    res.alpha2_for_target = res.fit.invert(target_cos);
    // cos(theta) rises with alpha2 for a wetting law, so interpolate on it.
    res.alpha2_for_target_interp = calibration::monotone_inverse_of_points(xs, ys, target_cos);
    if (!res.alpha2_for_target_interp && !(*res.alpha2_for_target >= 0)) {
      std::ostringstream m;
      m << "contact-angle calibration: the target " << *target_theta_deg
        << " deg lies above every measured theta_s and the line gives alpha2 = "
        << *res.alpha2_for_target << " J (allowed >= 0); use smaller alpha2 points";
      throw std::runtime_error(m.str());
    }
  }
  return res;
}

}  // namespace dca::studies
