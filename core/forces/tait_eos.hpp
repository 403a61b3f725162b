// Tait equation of state, Eq. 5 of Bao et al. (arXiv:1804.02770):
//   P = (c^2 rho0 / chi) [ (rho/rho0)^chi - 1 ],  chi = 7.
// Negative pressure is kept: the free droplet's liquid is under tension near its
// surface, and clamping it would change the surface tension (MODEL.md).
#pragma once

#include <cmath>

namespace dca::core {

struct TaitEos {
  double rho0;
  double c;
  double chi;

  double stiffness() const { return c * c * rho0 / chi; }
  double pressure(double rho) const {
    const double ratio = rho / rho0;
    // chi = 7 is the common case; a multiply chain beats pow() in the step loop.
    const double pw = (chi == 7.0) ? ratio * ratio * ratio * ratio * ratio * ratio * ratio
                                   : std::pow(ratio, chi);
    return stiffness() * (pw - 1.0);
  }
};

}  // namespace dca::core
