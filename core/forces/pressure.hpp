// Symmetric SPH pressure gradient, Eq. 9 of Bao et al. (arXiv:1804.02770)
// (docs/model.md, "Forces in the code": pressure):
//   (dv_i/dt)_P = - sum_j m_j (P_i/rho_i^2 + P_j/rho_j^2) grad_i W_ij,
// with P from the Tait equation of state (Eq. 5, tait_eos.hpp). Antisymmetric in
// (i, j), so it conserves linear momentum pair by pair.
//
// How a liquid-solid pair is treated (/forces/pressure/wall). symmetric
// (default): Eq. 9 with the solid particle's own summation pressure, floored at
// zero so that a wall's density deficit never sucks liquid in; the pair term is
// then the same antisymmetric form as between liquids and the drop comes to
// rest. mirror: the liquid's own pressure, floored at zero, stands in for the
// wall's, 2 max(P_i,0)/rho_i^2; measured to keep particles near the wall
// agitated (v_rms ~0.1 m/s on the quick sessile drop, against ~1e-4 m/s symmetric).
#pragma once

#include <array>
#include <string_view>
#include <tuple>
#include <variant>

#include "core/forces/force_model.hpp"
#include "core/options.hpp"
#include "core/params.hpp"

namespace dca::core {

enum class WallPressure { symmetric, mirror };
inline constexpr EnumOption<WallPressure, 2> kWallPressureOption{
    "forces.pressure.wall",
    "mode",
    "the pressure term of a liquid-solid pair",
    {{{"symmetric", WallPressure::symmetric, "Eq. 9 with the solid's own pressure, floored at 0"},
      {"mirror", WallPressure::mirror,
       "the liquid's own pressure for the wall's, 2 max(P_i,0)/rho_i^2"}}}};

struct Pressure {
  static constexpr std::string_view kKey = "pressure";
  WallPressure wall = WallPressure::symmetric;

  static constexpr std::array<ParamSpec<Pressure>, 0> kParams{};
  static constexpr std::tuple kOptions{EnumField{&kWallPressureOption, &Pressure::wall}};

  // Eq. 9 for every pair, solids with their own (floored) pressure.
  struct Symmetric {
    static constexpr bool enabled = true;
    template <class P, class L>
    DCA_INLINE auto kernel_term(const P& p, const L&) const {
      return p.pri + p.prj;
    }
  };
  // Solid neighbours mirror the liquid: 2 max(P_i,0)/rho_i^2 (p.pwi). It acts
  // against solids within the kernel support, so cells near a solid are split off.
  struct Mirror {
    static constexpr bool enabled = true;
    double support = 0;
    double solid_reach() const { return support; }
    template <class P, class L>
    DCA_INLINE auto kernel_term(const P& p, const L&) const {
      if constexpr (P::kSolids)
        return p.sj != decltype(p.sj)(0) ? p.pwi : p.pri + p.prj;
      else
        return p.pri + p.prj;
    }
  };
  using Prepared = std::variant<Symmetric, Mirror>;
  // Mirror only where the scene has solids to mirror.
  Prepared prepare(const ForceContext& ctx) const {
    if (ctx.solids && wall == WallPressure::mirror) return Mirror{ctx.support};
    return Symmetric{};
  }
};

}  // namespace dca::core
