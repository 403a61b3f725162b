// Spline-combination pairwise force after Liu, Meakin & Huang (2006),
// Comput. Mater. Sci. 36:179 (and Tartakovsky & Meakin 2005):
//   F_ij = S (alpha_ij / L0) [ C w(r/h1) - w(r/h2) ] r_hat_ij,
// w the dimensionless cubic spline of Eq. 15. The force itself (not a potential)
// is the spline combination, so it has a hard core (F(0) > 0). C = 0 (default)
// means zero mean-field virial, C = (h2/h1)^(dim+1). Kept as a named variant for
// comparison; with a range of ~3 L0 it freezes (docs/model.md).
#pragma once

#include <array>
#include <cmath>

#include "core/kernels.hpp"
#include "core/params.hpp"

namespace dca::core {

struct LiuMeakinHuang {
  static constexpr const char* kName = "liu_meakin_huang";
  double S;
  double C;
  double h1_over_h;
  double h2_over_h;

  static constexpr std::array<ParamSpec<LiuMeakinHuang>, 4> kParams{{
      {"S", "-", 6.913e-2, 0.0, 1e6, false, false,
       "strength (mean-field gamma = 0.28 N/m at alpha1 = 5.42e-4 J)", &LiuMeakinHuang::S},
      {"C", "-", 0.0, 0.0, 1e6, false, false,
       "repulsive amplitude; 0 = zero mean-field virial (auto)", &LiuMeakinHuang::C},
      {"h1_over_h", "-", 0.25, 0.0, 10.0, true, false, "repulsive spline width / h",
       &LiuMeakinHuang::h1_over_h},
      {"h2_over_h", "-", 0.5, 0.0, 10.0, true, false, "attractive spline width / h",
       &LiuMeakinHuang::h2_over_h},
  }};

  struct Prepared;
  Prepared prepare(double h, double L0, int dim) const;
};

struct LiuMeakinHuang::Prepared : LiuMeakinHuang {
  static constexpr bool enabled = true;
  double h1 = 0, h2 = 0, amp = 0, scale = 0;
  double range() const { return 2.0 * (h1 > h2 ? h1 : h2); }
  double f(double r) const { return f_t(r); }
  template <class R>
  DCA_INLINE R f_t(R r) const {
    using W = CubicSplineKernel<2>;
    return R(scale) * (R(amp) * W::shape(r / R(h1)) - W::shape(r / R(h2)));
  }
  template <class R>
  DCA_INLINE R f_of(R r, R /*r2*/) const {
    return f_t(r);
  }
};

inline LiuMeakinHuang::Prepared LiuMeakinHuang::prepare(double h, double L0, int dim) const {
  Prepared p{*this};
  p.h1 = h1_over_h * h;
  p.h2 = h2_over_h * h;
  p.amp = C > 0.0 ? C : std::pow(p.h2 / p.h1, dim + 1);
  p.scale = S / L0;
  return p;
}

}  // namespace dca::core
