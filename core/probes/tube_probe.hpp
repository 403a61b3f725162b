// Capillary-tube meniscus probe (docs/model.md scene 3; Bao et al. Sec. 3.2). The
// interface is the top liquid particle of each column of width L0 between the
// walls. The macroscopic angle (theta_d): one circle (geometric least squares)
// through the columns at least macro_from (default: the forces' reach) from
// either wall, outside the wall's force field, met with each wall through the
// liquid (contact_angle_vertical), the same definition as the sessile probe's.
// The near-wall angle (theta_local): on each wall a circle through the columns
// from exclude_layers to exclude_layers + local_width from it (the paper
// excludes the first three liquid layers), as the sessile probe's near-wall
// fit. The near-wall slope (near_slope): on each wall the least-squares slope
// dh/dn of the interface points of columns 1 to 3 (centres 1.5 to 3.5 L0 from
// the wall) against their distance n from it; linear in the particles'
// heights, so that the probe can average it over samples before turning it
// into an angle (90 deg + atan(dh/dn)), which a circle fit on a few jumping
// points does not allow. The contact line on each wall is the macroscopic circle's
// intersection with the wall nearest the interface's end there; its speed v_t is
// the least-squares slope of that height over the samples of the last
// speed_window seconds, and Ca = eta |v_t| / gamma with gamma from the
// surface-tension calibration (/probes/tube/gamma).
//
// "Stable" (which samples a run's summary keeps): the substrate has travelled at
// least skip_travel, and the smoothed contact-line speed is within speed_tol
// (relative) of the substrate speed on both walls. For a substrate at rest every
// sample after the settle time is kept.
#pragma once

#include <array>
#include <string>

#include "core/params.hpp"
#include "core/particles.hpp"
#include "core/probes/tube.hpp"

namespace dca::core {

struct TubeMeasurement {
  bool ok = false;
  std::string error;
  double theta_left = 0, theta_right = 0, theta_mean = 0;  // degrees, through the liquid
  double local_left = 0, local_right = 0;  // the near-wall fits (degrees; NaN where they fail)
  double near_slope_left = 0, near_slope_right = 0;  // dh/dn at 1.5-3.5 L0 (NaN: < 2 points)
  double y_contact_left = 0, y_contact_right = 0;    // contact-line heights (m)
  double y_apex = 0;                                 // the fitted circle's height at mid-channel
  double radius = 0, rms = 0;  // signed radius: > 0 for a meniscus concave up (theta < 90)
  double y_first_left = 0, y_first_right = 0;  // top liquid particle within 1.5 L0 of each wall
  double circle_x = 0, circle_y = 0;           // the fitted circle's centre (m), for figures
  double x_wall_left = 0, x_wall_right = 0;    // the wall faces measured against (m)
  std::size_t n = 0;
};

// x_left, x_right: the walls' surfaces facing the liquid; reach (m) the
// forces' longest range, the default start of the macroscopic fit.
TubeMeasurement measure_tube(const Particles<2>& p, const TubeProbeSpec& spec, double L0,
                             double x_left, double x_right, double reach);

}  // namespace dca::core
