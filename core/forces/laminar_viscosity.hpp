// Laminar (physical) viscosity of Morris, Fox & Zhu (1997), J. Comput. Phys.
// 136:214, "Modeling low Reynolds number incompressible flows using SPH", Eq. 8
// (docs/model.md, "Forces in the code": laminar_viscosity):
//   dv_i/dt += sum_j m_j (eta_i + eta_j) / (rho_i rho_j) * x_ij . grad_i W_ij
//              / (r_ij^2 + 0.01 h^2) * v_ij,
// with eta the material's dynamic viscosity (/material/eta). It is not in Bao et
// al.'s model, whose only bulk dissipation is the Monaghan term; dca offers it so
// that the bulk viscosity is the eta that enters Ca and Eq. 18 (the slip channel
// checks Eq. 18 against it). solid_pairs = 0 leaves liquid-solid pairs out, so
// that a wall couples tangentially only through the interfacial viscous force.
#pragma once

#include <array>
#include <string_view>

#include "core/forces/force_model.hpp"
#include "core/params.hpp"

namespace dca::core {

struct LaminarViscosity {
  static constexpr std::string_view kKey = "laminar_viscosity";
  static constexpr std::string_view kExclusive = "bulk viscosity";
  double solid_pairs;

  static constexpr std::array<ParamSpec<LaminarViscosity>, 1> kParams{{
      {"solid_pairs", "-", 1.0, 0.0, 1.0, false, true,
       "1: also between liquid and solid particles; 0: liquid pairs only",
       &LaminarViscosity::solid_pairs},
  }};

  struct Prepared {
    static constexpr bool enabled = true;
    static constexpr std::string_view kExclusive = "bulk viscosity";
    double eta;           // from /material/eta
    double solid_weight;  // 1: acts on liquid-solid pairs, 0: liquid pairs only

    // Coefficient s with a_i += s * v_ij for one pair; dwdr_over_r = W'(r) / r.
    template <class R>
    DCA_INLINE R coefficient(R r2, R h, R dwdr_over_r, R mj, R rhoi, R rhoj) const {
      return mj * R(2 * eta) / (rhoi * rhoj) * dwdr_over_r * r2 / (r2 + R(0.01) * h * h);
    }
    template <class P, class L>
    DCA_INLINE auto dv_term(const P& p, const L&) const {
      using R = decltype(p.r2);
      const R on = R(1) - p.sj * (R(1) - R(solid_weight));
      return on * coefficient(p.r2, p.h, p.gw, p.mj, p.rhoi, p.rhoj);
    }
    // dt <= cfl_viscous h^2 / nu with nu = eta / rho0.
    double viscous_dt(const ForceContext& ctx, double cfl_viscous) const {
      const double nu = eta / ctx.rho0;
      return nu > 0 ? cfl_viscous * ctx.h * ctx.h / nu : kInf;
    }
  };
  Prepared prepare(const ForceContext& ctx) const {
    return {ctx.eta, solid_pairs != 0.0 ? 1.0 : 0.0};
  }
};

}  // namespace dca::core
