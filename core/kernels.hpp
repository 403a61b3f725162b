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
//
// With `smooth`, W and its gradient reach zero at r_c: with s = r^2/h^2 and
// E = exp(-s_c), W = sigma_s (e^{-s} - E (1 + s_c - s)), renormalised so that it
// integrates to one. A lattice pair at exactly r_c then adds nothing whichever
// side of r_c its rounded r^2 falls on, and the gradient moment is exact in the
// continuum (the surface term vanishes with W(r_c)). In 2D at 3h the shape
// changes by at most 6.2e-3 of W(0).
template <int Dim>
class GaussianKernel {
 public:
  GaussianKernel() = default;
  GaussianKernel(double h, double cutoff_over_h = 3.0, bool smooth = false)
      : h_(h), qc_(cutoff_over_h), smooth_(smooth) {
    // The constants every evaluation needs, once (w() runs per pair in the
    // kernel sums and the continuity density).
    shift1_ = smooth ? std::exp(-qc_ * qc_) : 0.0;
    shift0_ = shift1_ * (1.0 + qc_ * qc_);
    double s = 0;
    if constexpr (Dim == 1) s = 1.0 / (h * std::sqrt(std::numbers::pi));
    if constexpr (Dim == 2) s = 1.0 / (std::numbers::pi * h * h);
    if constexpr (Dim == 3) s = 1.0 / (std::pow(std::numbers::pi, 1.5) * h * h * h);
    sigma_ = smooth ? s / smooth_norm() : s;
  }

  double support() const { return qc_ * h_; }
  // E and E (1 + s_c) of the smooth shape; zero when truncated.
  double shift1() const { return shift1_; }
  double shift0() const { return shift0_; }
  double sigma() const { return sigma_; }
  // The smooth shape's integral as a fraction of the untruncated Gaussian's.
  double smooth_norm() const {
    const double qc = qc_, sc = qc * qc, e = std::exp(-sc);
    const double k = 2.0 / std::sqrt(std::numbers::pi);
    if constexpr (Dim == 1) return std::erf(qc) - k * e * (qc + 2.0 * qc * sc / 3.0);
    if constexpr (Dim == 2) return 1.0 - e * (1.0 + sc + 0.5 * sc * sc);
    if constexpr (Dim == 3)
      return std::erf(qc) - k * qc * e - 2.0 * k * e * (qc * sc / 3.0 + 2.0 * qc * sc * sc / 15.0);
  }
  // W at squared distance r2 (caller guarantees r2 < support^2).
  double w(double r2) const {
    const double s = r2 / (h_ * h_);
    return sigma_ * (fast_exp(-s) + (shift1_ * s - shift0_));
  }
  // (dW/dr)/r, so that grad_i W_ij = dwdr_over_r * (x_i - x_j).
  double dwdr_over_r(double r2) const {
    return -2.0 / (h_ * h_) * sigma_ * (fast_exp(-r2 / (h_ * h_)) - shift1_);
  }

 private:
  double h_ = 0, qc_ = 3.0;
  bool smooth_ = false;
  double sigma_ = 0, shift0_ = 0, shift1_ = 0;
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
