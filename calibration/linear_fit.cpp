#include "calibration/linear_fit.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dca::calibration {

std::optional<double> LinearFit::invert(double y) const {
  if (slope == 0.0) return std::nullopt;
  return (y - intercept) / slope;
}

LinearFit fit_linear(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size()) throw std::invalid_argument("fit_linear: x and y differ in length");
  if (x.size() < 2) throw std::invalid_argument("fit_linear: need at least two points");
  const double n = static_cast<double>(x.size());
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i]))
      throw std::invalid_argument("fit_linear: non-finite value");
    mx += x[i];
    my += y[i];
  }
  mx /= n;
  my /= n;
  double sxx = 0, sxy = 0, syy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
    syy += (y[i] - my) * (y[i] - my);
  }
  if (sxx == 0) throw std::invalid_argument("fit_linear: all x are equal");
  LinearFit f;
  f.n = x.size();
  f.slope = sxy / sxx;
  f.intercept = my - f.slope * mx;
  double ss_res = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double e = y[i] - (f.slope * x[i] + f.intercept);
    ss_res += e * e;
  }
  f.r2 = syy > 0 ? 1.0 - ss_res / syy : 1.0;
  if (x.size() > 2) {
    const double s2 = ss_res / (n - 2);
    f.slope_stderr = std::sqrt(s2 / sxx);
    f.intercept_stderr = std::sqrt(s2 * (1.0 / n + mx * mx / sxx));
  }
  return f;
}

}  // namespace dca::calibration

namespace dca::calibration {

std::optional<double> monotone_inverse(const std::vector<double>& x, const std::vector<double>& y,
                                       double target) {
  if (x.size() != y.size() || x.size() < 2) return std::nullopt;
  for (std::size_t k = 1; k < x.size(); ++k)
    if (!(x[k] > x[k - 1]) || !(y[k] > y[k - 1])) return std::nullopt;
  if (target < y.front() || target > y.back()) return std::nullopt;
  for (std::size_t k = 1; k < x.size(); ++k)
    if (target <= y[k])
      return x[k - 1] + (target - y[k - 1]) * (x[k] - x[k - 1]) / (y[k] - y[k - 1]);
  return x.back();
}

std::optional<double> monotone_inverse_of_points(const std::vector<double>& x,
                                                 const std::vector<double>& y, double target) {
  std::vector<std::size_t> idx(x.size());
  for (std::size_t k = 0; k < idx.size(); ++k) idx[k] = k;
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
  std::vector<double> sx, sy;
  for (auto k : idx) sx.push_back(x[k]), sy.push_back(y[k]);
  return monotone_inverse(sx, sy, target);
}

}  // namespace dca::calibration
