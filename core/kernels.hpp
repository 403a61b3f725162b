// SPH kernels as stateless value types, normalised per dimension.
#pragma once

#include <cmath>
#include <numbers>

#include "core/fast_exp.hpp"

namespace dca::core {

// Gaussian kernel, Eq. 7 of Bao et al. (arXiv:1804.02770):
//   W(r, h) = sigma_d exp(-r^2/h^2),  sigma_1 = 1/(h sqrt(pi)), sigma_2 = 1/(pi h^2),
//   sigma_3 = 1/(pi^{3/2} h^3),
// truncated at r_c = cutoff_over_h * h (default 3h, as PySPH). The truncation is not
// renormalised: in 2D the mass deficit is exp(-q_c^2) (1.2e-4 at 3h) and the
// gradient-moment deficit exp(-q_c^2)(1 + q_c^2) (1.2e-3 at 3h).
template <int Dim>
struct GaussianKernel {
  double h;
  double cutoff_over_h = 3.0;

  double support() const { return cutoff_over_h * h; }
  double sigma() const {
    if constexpr (Dim == 1) return 1.0 / (h * std::sqrt(std::numbers::pi));
    if constexpr (Dim == 2) return 1.0 / (std::numbers::pi * h * h);
    if constexpr (Dim == 3) return 1.0 / (std::pow(std::numbers::pi, 1.5) * h * h * h);
  }
  // W at squared distance r2 (caller guarantees r2 < support^2).
  double w(double r2) const { return sigma() * fast_exp(-r2 / (h * h)); }
  // (dW/dr)/r, so that grad_i W_ij = dwdr_over_r * (x_i - x_j).
  double dwdr_over_r(double r2) const { return -2.0 / (h * h) * w(r2); }
};

// Cubic spline W_e of Eq. 15, support 2 h_k:
//   w(q) = 1 - 1.5 q^2 + 0.75 q^3 (q <= 1),  0.25 (2 - q)^3 (1 < q <= 2),  0 beyond.
// Dimensionless (w(0) = 1) by default, as the paper's alpha in joules requires
// (docs/model.md); `normalised` multiplies by sigma_d so that it integrates to one.
template <int Dim>
struct CubicSplineKernel {
  double h;
  bool normalised = false;

  double support() const { return 2.0 * h; }
  double sigma() const {
    if (!normalised) return 1.0;
    if constexpr (Dim == 1) return 2.0 / (3.0 * h);
    if constexpr (Dim == 2) return 10.0 / (7.0 * std::numbers::pi * h * h);
    if constexpr (Dim == 3) return 1.0 / (std::numbers::pi * h * h * h);
  }
  // Written as selects, not branches, so that a loop over pairs vectorises.
  template <class R>
  static R shape(R q) {
    const R t = R(2) - q;
    const R inner = R(1) - R(1.5) * q * q + R(0.75) * q * q * q, outer = R(0.25) * t * t * t;
    return q <= R(1) ? inner : (q <= R(2) ? outer : R(0));
  }
  // d shape / dq
  template <class R>
  static R dshape(R q) {
    const R t = R(2) - q;
    const R inner = R(-3) * q + R(2.25) * q * q, outer = R(-0.75) * t * t;
    return q <= R(1) ? inner : (q <= R(2) ? outer : R(0));
  }
  double w_r(double r) const { return sigma() * shape(r / h); }
  double dwdr(double r) const { return sigma() * dshape(r / h) / h; }
};

}  // namespace dca::core
