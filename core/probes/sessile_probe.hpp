// Sessile-droplet contact angle (docs/model.md scene 2; Bao et al. Sec. 3.1, Fig. 4a).
// Interface: liquid particles whose kernel sum sum_j (m_j/rho_j) W_ij, over liquid
// and solid neighbours, is below surface_threshold (a free surface leaves part of
// the kernel empty; next to a wall the solids fill it), and of those the
// outermost in each angular bin about the drop's centroid, so the fit sees one
// line of points. Liquid within exclude_layers L0 of the wall top is left out,
// as the paper excludes the first three liquid layers. On each side a circle is
// fitted (algebraic start, geometric least squares) to the interface points up
// to fit_height above the excluded band; theta is the angle between the wall
// line and the circle's tangent at their intersection, through the liquid.
// A foot: liquid in the excluded band reaching more than 2 L0 beyond a fitted
// contact point; its length is reported (it never enters the fit).
//
// That near-wall angle lies inside the wall forces' reach, where the interface
// bends in the wall's force field; an experimenter reads the angle off the drop
// as a whole. The macroscopic angle (theta_macro, the probe's theta_s) is that
// of one circle fitted to the whole cap's interface from macro_from above the
// wall (default: the forces' reach) up, met with the wall line. An independent
// check from the same particles (theta_cap): the circular cap whose area
// (sum of m/rho of the liquid) and height (top liquid particle + L0/2 above the
// wall) are the drop's, (1 - cos t)^2 / (t - sin t cos t) = h^2 / A.
#pragma once

#include <array>
#include <string>

#include "core/params.hpp"
#include "core/particles.hpp"
#include "core/probes/sessile.hpp"

namespace dca::core {

struct SessileSide {
  bool ok = false;
  double theta_deg = 0, x_contact = 0, rms = 0, foot = 0;
  double circle_x = 0, circle_y = 0, circle_r = 0;  // the fitted circle (m), for figures
  std::size_t n = 0;
  std::string error;  // why the side could not be measured
};

struct SessileMeasurement {
  SessileSide left, right;
  double theta_mean = 0;  // mean of the measured sides (the near-wall angle)
  SessileSide macro;      // the whole cap's circle (x_contact its right intersection; no foot)
  double theta_cap = 0;   // cap of the drop's area and height (degrees; NaN if none)
  double height = 0, area = 0;  // the drop's (m, m^2)
  double y_wall = 0, kinetic_energy = 0, v_rms = 0;
  std::size_t interface_points = 0;
};

// p.ksum must hold the kernel sums of the current state; reach (m) is the
// longest range of the forces, the default start of the macroscopic fit.
SessileMeasurement measure_sessile(const Particles<2>& p, const SessileProbeSpec& spec, double L0,
                                   double y_wall, double reach);

// The angle (degrees) of the circular cap of area A and height h on a line.
double cap_angle_deg(double area, double height);

}  // namespace dca::core
