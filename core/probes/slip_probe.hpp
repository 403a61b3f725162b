// Slip-channel probe (docs/model.md "Analytic checks"): a liquid layer between
// two walls moving tangentially (x) at U_bottom and U_top, sheared by them
// (Couette) or driven by a body force along x (Poiseuille). In the steady state
// u(y) is a line (fit_order 1) or a parabola (fit_order 2), and a Navier slip
// length on each wall is
//   Ls_bottom = (u(y_bottom) - U_bottom) / u'(y_bottom),
//   Ls_top = (U_top - u(y_top)) / u'(y_top),
// with y_bottom, y_top the walls' surfaces (the solid blocks' edges, half a
// spacing beyond the outer solid particles). Couette with slip on both walls:
// u(y) = U (y - y_bottom + Ls) / (H + 2 Ls). The fit takes the liquid
// particles in the central window_fraction of the layer's length (its ends
// are free surfaces unless x is periodic) and at least exclude_layers L0 from
// either wall.
#pragma once

#include <array>
#include <string>

#include "core/params.hpp"
#include "core/particles.hpp"
#include "core/probes/slip.hpp"

namespace dca::core {

struct SlipWalls {
  double y_bottom, y_top, u_bottom, u_top;
};

struct SlipMeasurement {
  bool ok = false;
  std::string error;
  double shear_rate = 0, u_mid = 0;  // b, and u at the channel's mid-height
  double slip_bottom = 0, slip_top = 0, slip_mean = 0;
  double u_first_bottom = 0, u_first_top = 0;  // mean u of the liquid within 1 L0 of each wall
  std::size_t n = 0;
};

SlipMeasurement measure_slip(const Particles<2>& p, const SlipProbeSpec& spec, double L0,
                             const SlipWalls& walls);

// The least-squares sums of one sample's fit (u = c0 + c1 s + c2 s^2, s = (y -
// ym) / half-height, c2 = 0 for the line): summed over samples they fit the
// time-averaged profile, which is steadier than averaging each sample's slip.
struct SlipSums {
  double n = 0, s1 = 0, s2 = 0, s3 = 0, s4 = 0, u = 0, s1u = 0, s2u = 0;
  SlipSums& operator+=(const SlipSums& o);
};
SlipSums slip_sums(const Particles<2>& p, const SlipProbeSpec& spec, double L0,
                   const SlipWalls& walls);
// The fit of pooled sums (the walls of the last sample).
SlipMeasurement fit_slip_sums(const SlipSums& sums, const SlipProbeSpec& spec,
                              const SlipWalls& walls);

}  // namespace dca::core
