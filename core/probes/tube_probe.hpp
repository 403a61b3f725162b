// Capillary-tube meniscus probe (docs/model.md scene 3; Bao et al. Sec. 3.2). The
// interface is the top liquid particle of each column of width L0 between the
// walls, leaving out the first exclude_layers columns next to each wall (the
// paper excludes the first three liquid layers); one circle is fitted to it
// (geometric least squares) and theta_d is its angle with each wall, through the
// liquid (contact_angle_vertical). The contact line on each wall is the circle's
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

namespace dca::core {

struct TubeProbeSpec {
  double every, exclude_layers, speed_window, skip_travel, speed_tol, gamma, stop_stderr,
      stop_min_samples, stop_window;
  static constexpr std::array<ParamSpec<TubeProbeSpec>, 9> kParams{{
      {"every", "steps", 100.0, 1.0, 1e9, false, true, "sampling cadence", &TubeProbeSpec::every},
      {"exclude_layers", "L0", 3.0, 0.0, 100.0, false, false,
       "liquid columns next to each wall left out of the fit", &TubeProbeSpec::exclude_layers},
      {"speed_window", "s", 1e-3, 0.0, 1e3, true, false,
       "contact-line speed: least-squares slope over this window", &TubeProbeSpec::speed_window},
      {"skip_travel", "m", 3e-4, 0.0, 1.0, false, false,
       "stable: the substrate has moved at least this far", &TubeProbeSpec::skip_travel},
      {"speed_tol", "-", 0.3, 0.0, 10.0, true, false,
       "stable: |v_t / v - 1| below this on both walls", &TubeProbeSpec::speed_tol},
      {"gamma", "N/m", 0.28, 0.0, 100.0, true, false,
       "surface tension for Ca (from the surface-tension calibration)", &TubeProbeSpec::gamma},
      {"stop_stderr", "deg", 0.0, 0.0, 90.0, false, false,
       "steady stop: end the run once theta_d's standard error is below this and its two "
       "halves agree (0 = run the whole travel)",
       &TubeProbeSpec::stop_stderr},
      {"stop_min_samples", "-", 30.0, 4.0, 1e9, false, true,
       "steady stop: at least this many stable samples", &TubeProbeSpec::stop_min_samples},
      {"stop_window", "s", 0.0, 0.0, 1e3, false, false,
       "steady stop: compare the last two windows of this length (0 = the two halves of "
       "all stable samples)",
       &TubeProbeSpec::stop_window},
  }};
};

struct TubeMeasurement {
  bool ok = false;
  std::string error;
  double theta_left = 0, theta_right = 0, theta_mean = 0;  // degrees, through the liquid
  double y_contact_left = 0, y_contact_right = 0;          // contact-line heights (m)
  double y_apex = 0;           // the fitted circle's height at mid-channel
  double radius = 0, rms = 0;  // signed radius: > 0 for a meniscus concave up (theta < 90)
  double y_first_left = 0, y_first_right = 0;  // top liquid particle within 1.5 L0 of each wall
  double circle_x = 0, circle_y = 0;           // the fitted circle's centre (m), for figures
  double x_wall_left = 0, x_wall_right = 0;    // the wall faces measured against (m)
  std::size_t n = 0;
};

// x_left, x_right: the walls' surfaces facing the liquid.
TubeMeasurement measure_tube(const Particles<2>& p, const TubeProbeSpec& spec, double L0,
                             double x_left, double x_right);

}  // namespace dca::core
