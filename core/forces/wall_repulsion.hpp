// Repulsive boundary force of Monaghan & Kajtar (2009), Comput. Phys. Commun.
// 180:1811, "SPH particle boundary forces for arbitrary boundaries", Eq. 3.1:
//   a_i += (K / beta) * W_hat(q) / r^2 * 2 m_j / (m_i + m_j) * x_ij,   q = r / h_w < 2,
//   W_hat(q) = (1/32) (1 + 5q/2 + 2q^2) (2 - q)^5   (Wendland shape, W_hat(0) = 1),
// for a liquid particle i and a solid particle j; beta = wall spacing / liquid
// spacing (1 on dca's lattices). The paper only says "similar to Ref. [50]"
// (docs/model.md); this is the form used with PySPH. K = 0.01 c^2 as MK2009 suggest,
// h_w = L0 so that it acts only within 2 L0 of a wall particle: a backstop
// against penetration, much weaker at the equilibrium stand-off (~L0) than the
// pair force's core.
#pragma once

#include <array>
#include <cmath>

#include "core/params.hpp"

namespace dca::core {

struct NoWallForce {
  static constexpr bool enabled = false;
};

struct MonaghanKajtarWall {
  static constexpr bool enabled = true;
  double K_over_c2;
  double h_over_L0;
  double beta;

  static constexpr std::array<ParamSpec<MonaghanKajtarWall>, 3> kParams{{
      {"K_over_c2", "-", 0.01, 0.0, 1e3, true, false, "strength K / c^2",
       &MonaghanKajtarWall::K_over_c2},
      {"h_over_L0", "-", 1.0, 0.0, 10.0, true, false, "range parameter h_w / L0 (acts to 2 h_w)",
       &MonaghanKajtarWall::h_over_L0},
      {"beta", "-", 1.0, 0.0, 100.0, true, false, "wall spacing / liquid spacing",
       &MonaghanKajtarWall::beta},
  }};

  double k_over_beta = 0, hw = 0, inv_hw = 0;
  void prepare(double c, double L0) {
    k_over_beta = K_over_c2 * c * c / beta;
    hw = h_over_L0 * L0;
    inv_hw = 1.0 / hw;
  }
  double range() const { return 2.0 * hw; }
  // Coefficient s with a_i += s * x_ij.
  template <class R>
  R coefficient(R r2, R mi, R mj) const {
    const R q = std::sqrt(r2) * R(inv_hw);
    const R t = R(2) - q, t2 = t * t;
    const R w = (R(1) + R(2.5) * q + R(2) * q * q) * t2 * t2 * t / R(32);
    const R value = R(k_over_beta) * w / r2 * R(2) * mj / (mi + mj);
    return q < R(2) ? value : R(0);
  }
};

}  // namespace dca::core
