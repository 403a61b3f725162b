// Contact-line pinning: static contact-angle hysteresis. A contact line on a
// real surface stays put while its angle lies anywhere in [theta_r, theta_a]:
// defects hold it until the unbalanced Young force gamma (cos theta_s - cos
// theta) exceeds what they can resist (Joanny & de Gennes, J. Chem. Phys. 81
// (1984) 552; de Gennes, Rev. Mod. Phys. 57 (1985) 827, section IV). Here that
// resistance is a threshold (dry, Coulomb-like) force per unit length on each
// contact line, against its motion relative to the wall:
//   F = -f_pin v_cl / max(|v_cl|, v_pin),  f_pin = gamma (cos theta_r - cos theta_a) / 2,
// so that a moving line feels f_pin whatever its speed and a line at rest up to
// f_pin (regularised below v_pin, which an explicit scheme needs). A line then
// advances at cos theta = cos theta_s - f_pin / gamma and recedes at cos theta_s
// + f_pin / gamma: at theta_a and theta_r when theta_s, the static angle alpha2
// gives, is their cosine midpoint (docs/model.md, "Contact-line pinning").
//
// It acts on the contact lines that the contact-line friction finds and follows
// (core/forces/contact_line_friction.hpp: its region and speed window), so a
// scene with pinning has that force too (zeta may be 0); core/simulation.cpp
// applies both.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <string_view>

#include "core/errors.hpp"
#include "core/forces/force_model.hpp"
#include "core/params.hpp"

namespace dca::core {

struct ContactLinePinning {
  static constexpr std::string_view kKey = "contact_line_pinning";
  // After the pair loop, like the friction whose lines it uses.
  static constexpr bool kAlwaysOn = true;
  static constexpr bool kAfterPairLoop = true;
  double theta_r, theta_a, gamma, v_pin;

  static constexpr std::array<ParamSpec<ContactLinePinning>, 4> kParams{{
      {"theta_r", "deg", 60.0, 0.0, 180.0, true, false,
       "receding angle, below 180: the line recedes once its angle falls below it",
       &ContactLinePinning::theta_r},
      {"theta_a", "deg", 70.0, 0.0, 180.0, true, false,
       "advancing angle, below 180: the line advances once its angle rises above it",
       &ContactLinePinning::theta_a},
      {"gamma", "N/m", 0.259, 0.0, 100.0, true, false,
       "surface tension that turns the window into a force (the calibration's)",
       &ContactLinePinning::gamma},
      {"v_pin", "m/s", 1e-3, 0.0, 10.0, true, false,
       "below this line speed the threshold force is linear in the speed (regularisation)",
       &ContactLinePinning::v_pin},
  }};

  struct Prepared {
    static constexpr bool enabled = false;
  };
  Prepared prepare(const ForceContext&) const { return {}; }

  // What the parameter ranges cannot say.
  void check(const std::string& path) const {
    if (!(theta_a < 180.0)) throw SceneError(path + "/theta_a", "allowed (0, 180) degrees");
    if (!(theta_r < 180.0)) throw SceneError(path + "/theta_r", "allowed (0, 180) degrees");
    if (theta_r > theta_a)
      throw SceneError(path + "/theta_r", "must not exceed theta_a (" + std::to_string(theta_a) +
                                              " deg): the receding angle is the smaller");
  }

  // The threshold force per unit length (N/m).
  double f_pin() const {
    constexpr double kDeg = std::numbers::pi / 180.0;
    return gamma * (std::cos(theta_r * kDeg) - std::cos(theta_a * kDeg)) / 2;
  }
  // Force per unit length along the wall against a contact line moving at v (m/s).
  double force(double v) const { return -f_pin() * v / std::max(std::abs(v), v_pin); }
};

}  // namespace dca::core
