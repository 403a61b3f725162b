// Tait equation of state, Eq. 5 of Bao et al. (arXiv:1804.02770):
//   P = (c^2 rho0 / chi) [ (rho/rho0)^chi - 1 ],  chi = 7.
// Negative pressure is kept by default (p_floor = -1e9 Pa): the liquid is under
// tension near a free surface. A floor (e.g. 0) removes that tension, which the
// SPH density deficit at a free surface otherwise adds to the surface tension.
#pragma once

#include <cmath>

namespace dca::core {

struct TaitEos {
  double rho0;
  double c;
  double chi;
  double p_floor = -1e9;

  double stiffness() const { return c * c * rho0 / chi; }
  double pressure(double rho) const {
    const double ratio = rho / rho0;
    // chi = 7 is the common case; a multiply chain beats pow() in the step loop.
    const double pw =
        (chi == 7.0) ? ratio * ratio * ratio * ratio * ratio * ratio * ratio : std::pow(ratio, chi);
    const double p = stiffness() * (pw - 1.0);
    return p > p_floor ? p : p_floor;
  }
};

}  // namespace dca::core
