// The alpha2 -> theta_s calibration (Bao et al., Sec. 3.1, Fig. 4): the sessile
// droplet for a list of alpha2, theta_s from the circle fit at both contact
// lines, a monotone model cos(theta_s) = k alpha2 + b (the mean-field Young law
// is linear in alpha2: cos theta = 2 alpha2/alpha1 - 1), and the alpha2 for a
// target angle, from that line and by interpolation between measured points.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "calibration/linear_fit.hpp"
#include "core/scene.hpp"
#include "studies/surface_tension.hpp"

namespace dca::studies {

// Six values from hydrophobic to hydrophilic, as fractions of alpha1.
std::vector<double> default_alpha2_fractions();

struct ContactAnglePoint {
  // theta_s the macroscopic angle; theta_local and its sides the near-wall fits;
  // theta_cap the cap of the drop's area and height (NaN where the probe has none).
  double alpha2 = 0, theta_s = 0, theta_std = 0, theta_left = 0, theta_right = 0;
  double theta_local = 0, theta_cap = 0;
  double rms_left = 0, rms_right = 0, foot_left = 0, foot_right = 0, wall_s = 0, t = 0;
  long steps = 0;
  std::string termination;
};

struct ContactAngleResult {
  std::string scene;
  std::string geometry = "sessile";  // the scene's probe: "sessile" or "tube" (at rest)
  double alpha1 = 0;
  std::vector<ContactAnglePoint> points;
  calibration::LinearFit fit;  // cos(theta_s) against alpha2
  std::optional<double> target_theta, alpha2_for_target, alpha2_for_target_interp;
  double wall_s = 0;
};

// Runs the calibration without a store, as calibrate_surface_tension does.
ContactAngleResult calibrate_contact_angle(const core::Scene& base,
                                           const std::vector<double>& alpha2,
                                           std::optional<double> target_theta_deg,
                                           const StudyProgressFn& progress = {});

ContactAnglePoint contact_angle_point(double alpha2, const core::RunResult& r);
// The geometry a contact-angle calibration measures in: "tube" for a scene with
// the tube probe (its meniscus at rest), else "sessile".
std::string contact_angle_geometry(const core::Scene& scene);
ContactAngleResult fit_contact_angle(const std::string& scene, double alpha1,
                                     std::vector<ContactAnglePoint> points,
                                     std::optional<double> target_theta_deg);

}  // namespace dca::studies
