// Monotone piecewise-cubic Hermite interpolation (Fritsch & Carlson 1980,
// SIAM J. Numer. Anal. 17:238, with the three-point end slopes of Fritsch &
// Butland), linear between two nodes. The inversions' surrogates interpolate
// their fits' ln A, B and theta_s with it: smooth across nodes, so a misfit has
// no kink (and no false minimum) on a simulated value; monotone, so a noisy fit
// does not make it overshoot.
#pragma once

#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

namespace dca::calibration {

// y(x) on the interval [x[k], x[k + 1]] at fraction f of it; x ascending,
// x.size() == y.size() >= 1 (a single node is constant).
inline double pchip(const std::vector<double>& x, const std::vector<double>& y, std::size_t k,
                    double f) {
  if (x.size() < 2) return y[0];
  const std::size_t m = x.size() - 1;  // intervals
  auto h = [&](std::size_t i) { return x[i + 1] - x[i]; };
  auto del = [&](std::size_t i) { return (y[i + 1] - y[i]) / h(i); };
  auto slope = [&](std::size_t i) {
    if (m == 1) return del(0);
    if (i == 0 || i == m) {
      // One-sided three-point slope, kept monotone.
      const std::size_t j = i == 0 ? 0 : m - 1, o = i == 0 ? 1 : m - 2;
      const double h0 = h(j), h1 = h(o), d0 = del(j), d1 = del(o);
      double d = ((2 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
      if (d * d0 <= 0)
        d = 0;
      else if (d0 * d1 <= 0 && std::abs(d) > 3 * std::abs(d0))
        d = 3 * d0;
      return d;
    }
    const double d0 = del(i - 1), d1 = del(i);
    if (d0 * d1 <= 0) return 0.0;
    const double w1 = 2 * h(i) + h(i - 1), w2 = h(i) + 2 * h(i - 1);
    return (w1 + w2) / (w1 / d0 + w2 / d1);
  };
  const double y0 = y[k], y1 = y[k + 1], hk = h(k);
  const double d0 = slope(k) * hk, d1 = slope(k + 1) * hk;
  const double f2 = f * f, f3 = f2 * f;
  return (2 * f3 - 3 * f2 + 1) * y0 + (f3 - 2 * f2 + f) * d0 + (-2 * f3 + 3 * f2) * y1 +
         (f3 - f2) * d1;
}

// The interval of x holding v (the first or last one outside x's range) and
// the fraction of it at v.
inline std::pair<std::size_t, double> pchip_interval(const std::vector<double>& x, double v) {
  if (x.size() < 2) return {0, 0.0};
  std::size_t k = 0;
  while (k + 2 < x.size() && v > x[k + 1]) ++k;
  const double f = x[k + 1] > x[k] ? (v - x[k]) / (x[k + 1] - x[k]) : 0;
  return {k, f};
}

}  // namespace dca::calibration
