// Repulsive boundary force of Monaghan & Kajtar (2009), Comput. Phys. Commun.
// 180:1811, "SPH particle boundary forces for arbitrary boundaries", Eq. 3.1
// (docs/model.md, "Forces in the code": wall_repulsion):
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
#include <string_view>

#include "core/forces/force_model.hpp"
#include "core/params.hpp"

namespace dca::core {

struct WallRepulsion {
  static constexpr std::string_view kKey = "wall_repulsion";
  double K_over_c2;
  double h_over_L0;
  double beta;

  static constexpr std::array<ParamSpec<WallRepulsion>, 3> kParams{{
      {"K_over_c2", "-", 0.01, 0.0, 1e3, true, false, "strength K / c^2",
       &WallRepulsion::K_over_c2},
      {"h_over_L0", "-", 1.0, 0.0, 10.0, true, false, "range parameter h_w / L0 (acts to 2 h_w)",
       &WallRepulsion::h_over_L0},
      {"beta", "-", 1.0, 0.0, 100.0, true, false, "wall spacing / liquid spacing",
       &WallRepulsion::beta},
  }};

  struct Prepared {
    static constexpr bool enabled = true;
    static constexpr bool kSolidOnly = true;
    double k_over_beta = 0, hw = 0, inv_hw = 0;
    DCA_INLINE double range() const { return 2.0 * hw; }
    double solid_reach() const { return range(); }
    // Coefficient s with a_i += s * x_ij.
    template <class R>
    DCA_INLINE R coefficient(R r2, R mi, R mj) const {
      const R q = std::sqrt(r2) * R(inv_hw);
      const R t = R(2) - q, t2 = t * t;
      const R w = (R(1) + R(2.5) * q + R(2) * q * q) * t2 * t2 * t / R(32);
      const R value = R(k_over_beta) * w / r2 * R(2) * mj / (mi + mj);
      return q < R(2) ? value : R(0);
    }
    template <class P, class L>
    DCA_INLINE auto dx_term(const P& p, const L&) const {
      using R = decltype(p.r2);
      const R rw2 = R(range() * range());
      const R f = coefficient(p.r2, p.mi, p.mj);
      return (p.other & (p.sj != R(0)) & (p.r2 < rw2)) ? f : R(0);
    }
  };
  Prepared prepare(const ForceContext& ctx) const {
    const double hw = h_over_L0 * ctx.L0;
    return {K_over_c2 * ctx.c * ctx.c / beta, hw, 1.0 / hw};
  }
};

}  // namespace dca::core
