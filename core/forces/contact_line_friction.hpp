// Contact-line friction: the dissipation at the contact line itself of the
// molecular-kinetic theory (Blake & Haynes 1969; Blake, J. Colloid Interface Sci.
// 299 (2006) 1, "The physics of moving wetting lines"), whose linear limit
// Ren & E (Phys. Fluids 19 (2007) 022101) found in molecular dynamics:
//   gamma (cos theta_s - cos theta) = zeta v_cl               (linear law, v_star = 0)
//   gamma (cos theta_s - cos theta) = zeta v_star asinh(v_cl / v_star)   (sinh law)
// with v_cl the contact line's speed relative to the wall (docs/model.md,
// "Contact-line friction"). Per unit depth (2D) each contact line feels the
// force F = -zeta v_cl (or the sinh law) along the wall, shared equally by the
// liquid particles of its contact-line region, so that the total does not
// depend on the resolution.
//
// Why v_cl is measured, not the particles' own sliding: a contact line advances
// by rolling (liquid from the interface is laid onto the wall) while the wall
// layer barely slides, so a friction on each particle's velocity relative to
// the wall cannot carry zeta v_cl. The region is the liquid within
// wall_distance_over_L0 of a wall surface whose summation density is below
// density_threshold rho0 (its kernel reaches past the free surface); its
// centroid's position along the wall, least-squares over speed_window, gives
// v_cl (core/contact_lines.cpp; core/simulation.cpp applies the force).
//
// Why split (the default): that v_cl lags the members' motion by about half
// the window, and a force of gain zeta / (members' mass) on a lagged speed
// oscillates and grows wherever the wall does not hold the members (a Navier
// slip length of 1-4 L0 at zeta/eta = 15-30, or zeta/eta = 60 without slip:
// penetration within milliseconds). The members' own mean sliding speed u is
// known now, so the law takes v_cl - <u> + u, <u> u's mean over the same
// window: in steady motion v_cl itself, in a transient the sliding at once
// and only the rolling (v_cl - <u>, which moves with the flow, not with the
// force) lagged.
#pragma once

#include <array>
#include <cmath>
#include <string_view>

#include "core/forces/force_model.hpp"
#include "core/params.hpp"

namespace dca::core {

struct ContactLineFriction {
  static constexpr std::string_view kKey = "contact_line_friction";
  // It acts after the pair loop (a force on each contact line, not on pairs): in
  // the loop it is one form that adds nothing, so the loop is compiled once for it.
  static constexpr bool kAlwaysOn = true;
  static constexpr bool kAfterPairLoop = true;  // core/simulation.cpp applies it
  double zeta, v_star, density_threshold, wall_distance_over_L0, speed_window, foot_extent_over_L0,
      split;  // split: 1 or 0 (a number, as every scene parameter here)

  static constexpr std::array<ParamSpec<ContactLineFriction>, 7> kParams{{
      {"zeta", "Pa s", 0.0, 0.0, 1e4, false, false,
       "contact-line friction coefficient: force per unit length zeta v_cl",
       &ContactLineFriction::zeta},
      {"v_star", "m/s", 0.0, 0.0, 1e3, false, false, "sinh law's speed scale (0 = the linear law)",
       &ContactLineFriction::v_star},
      {"density_threshold", "-", 0.85, 0.0, 2.0, true, false,
       "contact-line region: near-wall liquid with rho below this times rho0",
       &ContactLineFriction::density_threshold},
      {"wall_distance_over_L0", "L0", 1.5, 0.0, 20.0, true, false,
       "contact-line region: liquid this close to a wall surface",
       &ContactLineFriction::wall_distance_over_L0},
      {"speed_window", "s", 1e-3, 0.0, 1.0, true, false,
       "contact-line speed: least-squares slope of its position over this window",
       &ContactLineFriction::speed_window},
      {"foot_extent_over_L0", "L0", 0.0, 0.0, 50.0, false, false,
       "keep the region's members this close along the wall to its foot at the meniscus, "
       "leaving a film out of the line (0 = the whole region)",
       &ContactLineFriction::foot_extent_over_L0},
      {"split", "-", 1.0, 0.0, 1.0, false, false,
       "1: the members' sliding enters the line's speed undelayed (v_cl - <u> + u); 0: v_cl "
       "as measured (physics version 2, unstable with a slip length)",
       &ContactLineFriction::split},
  }};

  // Written only when set, so that scenes from before it keep their run identity.
  bool written(std::string_view key) const {
    return key != "foot_extent_over_L0" || foot_extent_over_L0 > 0;
  }

  // Nothing in the pair loop.
  struct Prepared {
    static constexpr bool enabled = false;
  };
  Prepared prepare(const ForceContext&) const { return {}; }

  // Force per unit length along the wall against a contact line moving at v (m/s).
  double force(double v) const {
    if (v_star > 0) return -zeta * v_star * std::asinh(v / v_star);
    return -zeta * v;
  }
};

}  // namespace dca::core
