// Uniform body force g (Eq. 20 of Bao et al.); 9.8 m/s^2 downward (-y) where used.
#pragma once

#include <array>

#include "core/params.hpp"

namespace dca::core {

struct Gravity {
  double gx;
  double gy;
  double gz;

  static constexpr std::array<ParamSpec<Gravity>, 3> kParams{{
      {"gx", "m/s^2", 0.0, -1e4, 1e4, false, false, "x component", &Gravity::gx},
      {"gy", "m/s^2", -9.8, -1e4, 1e4, false, false, "y component (up is +y)", &Gravity::gy},
      {"gz", "m/s^2", 0.0, -1e4, 1e4, false, false, "z component (3D only)", &Gravity::gz},
  }};
};

}  // namespace dca::core
