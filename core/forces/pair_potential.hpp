// The paper's pairwise cohesion/adhesion potential, Eqs. 13-15 of Bao et al.
// (arXiv:1804.02770):
//   U(r) = alpha_ij [ C W_e(r, h1) - D W_e(r, h2) ],  F_ij = -U'(r) r_hat_ij,
// with W_e the dimensionless cubic spline (w(0) = 1), support 2 h_k. The paper
// gives no C, D, h1, h2 (only h1, h2 <= 0.5 h). The defaults, C = (h2/h1)^2 D with
// h1 = 0.33 h, h2 = 0.5 h, D = 0.02, are the only setting docs/model.md found stable;
// it is solid-like (see README), which is why it is not dca's default law.
#pragma once

#include <array>

#include "core/kernels.hpp"
#include "core/params.hpp"

namespace dca::core {

struct PaperPotential {
  static constexpr const char* kName = "paper_potential";
  double C;
  double D;
  double h1_over_h;
  double h2_over_h;

  static constexpr std::array<ParamSpec<PaperPotential>, 4> kParams{{
      {"C", "-", 0.045913682277318645, 0.0, 1e6, false, false,
       "repulsive amplitude (default (h2/h1)^2 D)", &PaperPotential::C},
      {"D", "-", 0.02, 0.0, 1e6, false, false, "attractive amplitude", &PaperPotential::D},
      {"h1_over_h", "-", 0.33, 0.0, 10.0, true, false, "repulsive spline width / h",
       &PaperPotential::h1_over_h},
      {"h2_over_h", "-", 0.5, 0.0, 10.0, true, false, "attractive spline width / h",
       &PaperPotential::h2_over_h},
  }};

  struct Prepared;
  Prepared prepare(double h, double L0, int dim) const;
};

struct PaperPotential::Prepared : PaperPotential {
  static constexpr bool enabled = true;
  double h1 = 0, h2 = 0;
  double range() const { return 2.0 * (h1 > h2 ? h1 : h2); }
  // Force per unit alpha (1/m), positive = repulsive.
  double f(double r) const { return f_t(r); }
  template <class R>
  DCA_INLINE R f_t(R r) const {
    using S = CubicSplineKernel<2>;
    return -(R(C) * S::dshape(r / R(h1)) / R(h1) - R(D) * S::dshape(r / R(h2)) / R(h2));
  }
  template <class R>
  DCA_INLINE R f_of(R r, R /*r2*/) const {
    return f_t(r);
  }
};

inline PaperPotential::Prepared PaperPotential::prepare(double h, double /*L0*/,
                                                        int /*dim*/) const {
  Prepared p{*this};
  p.h1 = h1_over_h * h;
  p.h2 = h2_over_h * h;
  return p;
}

}  // namespace dca::core
