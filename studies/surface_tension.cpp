#include "studies/surface_tension.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace dca::studies {

std::vector<double> paper_alpha1_values() {
  std::vector<double> v;
  for (int k = 0; k < 7; ++k) v.push_back(2.0e-5 + k * (5.5e-4 - 2.0e-5) / 6.0);
  return v;
}

SurfaceTensionPoint surface_tension_point(double alpha1, const core::RunResult& r) {
  SurfaceTensionPoint p;
  p.alpha1 = alpha1;
  p.termination = core::to_string(r.reason);
  p.steps = r.steps;
  p.t = r.t;
  p.wall_s = r.wall_s;
  if (!core::is_failure(r.reason) && r.summary.count("gamma")) {
    p.gamma = r.summary.at("gamma");
    p.gamma_std = r.summary.at("gamma_std");
    p.radius = r.summary.at("radius");
    p.pressure_bulk = r.summary.at("pressure_bulk");
    p.shape_error = r.summary.at("shape_error");
  } else {
    p.gamma = std::numeric_limits<double>::quiet_NaN();
  }
  return p;
}

SurfaceTensionResult fit_surface_tension(const std::string& scene,
                                         std::vector<SurfaceTensionPoint> points,
                                         std::optional<double> target_gamma) {
  SurfaceTensionResult res;
  res.scene = scene;
  res.target_gamma = target_gamma;
  res.points = std::move(points);
  std::vector<double> xs, ys;
  for (const auto& p : res.points)
    if (std::isfinite(p.gamma)) xs.push_back(p.alpha1), ys.push_back(p.gamma);
  if (xs.size() < 2)
    throw std::runtime_error("surface-tension calibration: fewer than two runs gave a gamma");
  res.fit = calibration::fit_linear(xs, ys);
  if (target_gamma) {
    // gamma rises with alpha1 (Bao et al. Fig. 3b). A line that does not rise
    // by at least twice its standard error is noise: its inverse, anywhere
    // from -1 to 1 J, was once stored as a calibration.
    if (!(res.fit.slope > 2 * res.fit.slope_stderr)) {
      std::ostringstream m;
      m << "surface-tension calibration: gamma does not rise with alpha1 over the " << xs.size()
        << " measured points (slope " << res.fit.slope << " +- " << res.fit.slope_stderr
        << " N/m per J, gamma " << *std::min_element(ys.begin(), ys.end()) << " .. "
        << *std::max_element(ys.begin(), ys.end())
        << " N/m), so no alpha1 can be read off for the target " << *target_gamma
        << " N/m; use a wider alpha1 range, a larger droplet or longer runs";
      throw std::runtime_error(m.str());
    }
    res.alpha1_for_target = res.fit.invert(*target_gamma);
    res.alpha1_for_target_interp = calibration::monotone_inverse_of_points(xs, ys, *target_gamma);
    if (!res.alpha1_for_target_interp && !(*res.alpha1_for_target > 0)) {
      std::ostringstream m;
      m << "surface-tension calibration: the target " << *target_gamma
        << " N/m lies below every measured gamma (" << *std::min_element(ys.begin(), ys.end())
        << " .. " << *std::max_element(ys.begin(), ys.end())
        << " N/m) and the line gives alpha1 = " << *res.alpha1_for_target
        << " J (allowed > 0); use smaller alpha1 points";
      throw std::runtime_error(m.str());
    }
  }
  return res;
}

}  // namespace dca::studies
