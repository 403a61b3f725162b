// Monaghan artificial viscosity, Eqs. 10-12 of Bao et al. (arXiv:1804.02770),
// after Monaghan (1992), Annu. Rev. Astron. Astrophys. 30:543 (docs/model.md,
// "Forces in the code": artificial_viscosity):
//   Pi_ij = (-alpha cbar mu + beta mu^2) / rhobar   if v_ij . x_ij < 0, else 0,
//   mu = h v_ij . x_ij / (r^2 + 0.01 h^2),
// added to the pressure term's P_i/rho_i^2 + P_j/rho_j^2 (Eq. 9). Its effective
// kinematic viscosity in 2D is about alpha h c / 8 (docs/model.md); it is the only
// dissipation in the bulk, the material eta enters only Ca and Eq. 18.
// With solid_pairs = 1 (default) it also acts between liquid and solid particles,
// which gives a wall a tangential friction of its own; solid_pairs = 0 leaves the
// interfacial viscous force (Eqs. 16-19) as the only tangential wall coupling,
// which is what Eq. 18's slip length assumes.
#pragma once

#include <array>
#include <string_view>

#include "core/forces/force_model.hpp"
#include "core/params.hpp"

namespace dca::core {

struct ArtificialViscosity {
  static constexpr std::string_view kKey = "artificial_viscosity";
  static constexpr std::string_view kExclusive = "bulk viscosity";
  double alpha;
  double beta;
  double solid_pairs;

  static constexpr std::array<ParamSpec<ArtificialViscosity>, 3> kParams{{
      {"alpha", "-", 1.0, 0.0, 100.0, false, false, "linear (bulk) coefficient",
       &ArtificialViscosity::alpha},
      {"beta", "-", 0.0, 0.0, 100.0, false, false, "quadratic (shock) coefficient",
       &ArtificialViscosity::beta},
      {"solid_pairs", "-", 1.0, 0.0, 1.0, false, true,
       "1: also between liquid and solid particles; 0: liquid pairs only",
       &ArtificialViscosity::solid_pairs},
  }};

  struct Prepared {
    static constexpr bool enabled = true;
    static constexpr std::string_view kExclusive = "bulk viscosity";
    // The pair loop computes 1 / denominator once, shared with the pair force's
    // 1/r (one division: the slowest vector instruction in the loop).
    static constexpr bool kSharedDenominator = true;
    double alpha, beta, c;
    double solid_weight;  // 1: acts on liquid-solid pairs, 0: liquid pairs only

    // (r^2 + 0.01 h^2) rhobar, so that mu / rhobar = h v_ij . x_ij / denominator.
    template <class R>
    DCA_INLINE static R denominator(R r2, R h, R rhobar) {
      return (r2 + R(0.01) * h * h) * rhobar;
    }
    // Pi_ij with inv = 1 / denominator given; with m = mu / rhobar,
    // Pi = -alpha cbar m + beta m^2 rhobar.
    template <class R>
    DCA_INLINE R pi_inv(R vx, R h, R cbar, R rhobar, R inv) const {
      const R m = h * vx * inv;
      const R value = (-R(alpha) * cbar + R(beta) * m * rhobar) * m;
      return vx < R(0) ? value : R(0);
    }
    static constexpr bool kReadsVx = true;  // kernel_term reads p.vx()
    template <class P, class L>
    DCA_INLINE auto kernel_term(const P& p, const L&) const {
      using R = decltype(p.r2);
      const R on = R(1) - p.sj * (R(1) - R(solid_weight));
      return on * pi_inv(p.vx(), p.h, R(c), p.rhobar, p.inv_den);
    }
    // Effective kinematic viscosity alpha h c / 8; dt <= cfl_viscous h^2 / nu.
    double nu_effective(double h) const { return alpha * h * c / 8.0; }
    double viscous_dt(const ForceContext& ctx, double cfl_viscous) const {
      const double nu = nu_effective(ctx.h);
      return nu > 0 ? cfl_viscous * ctx.h * ctx.h / nu : kInf;
    }
  };
  Prepared prepare(const ForceContext& ctx) const {
    return {alpha, beta, ctx.c, solid_pairs != 0.0 ? 1.0 : 0.0};
  }
};

}  // namespace dca::core
