// Composite Gauss-Legendre quadrature shared by the tests that integrate
// kernels and force laws independently of the library's own integrals.
#pragma once

#include <cmath>
#include <numbers>
#include <vector>

namespace dca::test {

// Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n).
struct GaussLegendre {
  std::vector<double> x, w;
  explicit GaussLegendre(int n) : x(n), w(n) {
    for (int i = 0; i < n; ++i) {
      double z = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5)), dp = 0;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1, p1 = z;
        for (int k = 2; k <= n; ++k) {
          const double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        dp = n * (z * p1 - p0) / (z * z - 1);
        const double dz = p1 / dp;
        z -= dz;
        if (std::abs(dz) < 1e-16) break;
      }
      x[i] = z;
      w[i] = 2.0 / ((1 - z * z) * dp * dp);
    }
  }
};

// Composite Gauss-Legendre over [a, b] split at the given interior breaks (so that
// piecewise polynomials are integrated exactly), `panels` panels per piece.
template <class F>
double integrate_1d(F&& f, std::vector<double> breaks, int panels = 40) {
  static const GaussLegendre gl(10);
  double s = 0;
  for (std::size_t p = 0; p + 1 < breaks.size(); ++p) {
    const double a = breaks[p], b = breaks[p + 1], d = (b - a) / panels;
    for (int k = 0; k < panels; ++k) {
      const double lo = a + k * d, mid = lo + 0.5 * d;
      for (std::size_t i = 0; i < gl.x.size(); ++i)
        s += 0.5 * d * gl.w[i] * f(mid + 0.5 * d * gl.x[i]);
    }
  }
  return s;
}

}  // namespace dca::test
