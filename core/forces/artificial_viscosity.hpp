// Monaghan artificial viscosity, Eqs. 10-12 of Bao et al. (arXiv:1804.02770),
// after Monaghan (1992), Annu. Rev. Astron. Astrophys. 30:543:
//   Pi_ij = (-alpha cbar mu + beta mu^2) / rhobar   if v_ij . x_ij < 0, else 0,
//   mu = h v_ij . x_ij / (r^2 + 0.01 h^2).
// Its effective kinematic viscosity in 2D is about alpha h c / 8 (docs/model.md); it is
// the only dissipation in the bulk, the material eta enters only Ca and Eq. 18.
// With solid_pairs = 1 (default) it also acts between liquid and solid particles,
// which gives a wall a tangential friction of its own; solid_pairs = 0 leaves the
// interfacial viscous force (Eqs. 16-19) as the only tangential wall coupling,
// which is what Eq. 18's slip length assumes.
#pragma once

#include <array>

#include "core/params.hpp"

namespace dca::core {

struct NoViscosity {
  static constexpr bool enabled = false;
};

struct MonaghanViscosity {
  static constexpr bool enabled = true;
  double alpha;
  double beta;
  double solid_pairs;

  static constexpr std::array<ParamSpec<MonaghanViscosity>, 3> kParams{{
      {"alpha", "-", 1.0, 0.0, 100.0, false, false, "linear (bulk) coefficient",
       &MonaghanViscosity::alpha},
      {"beta", "-", 0.0, 0.0, 100.0, false, false, "quadratic (shock) coefficient",
       &MonaghanViscosity::beta},
      {"solid_pairs", "-", 1.0, 0.0, 1.0, false, true,
       "1: also between liquid and solid particles; 0: liquid pairs only",
       &MonaghanViscosity::solid_pairs},
  }};
  bool acts_on_solids() const { return solid_pairs != 0.0; }

  // Pi_ij for one pair; the caller passes the pair averages cbar and rhobar.
  // One division per pair (with m = mu / rhobar, Pi = -alpha cbar m + beta m^2 rhobar):
  // divisions are the slowest vector instructions in the pair loop.
  template <class R>
  R pi(R vx, R r2, R h, R cbar, R rhobar) const {
    return pi_inv(vx, h, cbar, rhobar, R(1) / ((r2 + R(0.01) * h * h) * rhobar));
  }
  // The same with inv = 1 / ((r^2 + 0.01 h^2) rhobar) given, so that the pair
  // loop can share one division with the pair force's 1/r.
  template <class R>
  R pi_inv(R vx, R h, R cbar, R rhobar, R inv) const {
    const R m = h * vx * inv;
    const R value = (-R(alpha) * cbar + R(beta) * m * rhobar) * m;
    return vx < R(0) ? value : R(0);
  }
  template <class R>
  static R denominator(R r2, R h, R rhobar) {
    return (r2 + R(0.01) * h * h) * rhobar;
  }
  // Effective kinematic viscosity used for the viscous time-step limit.
  double nu_effective(double h, double c) const { return alpha * h * c / 8.0; }
};

}  // namespace dca::core
