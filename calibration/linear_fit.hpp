// Ordinary least-squares line y = slope x + intercept, with R^2; used for the
// alpha1 -> gamma calibration (Bao et al. Fig. 3b find gamma linear in alpha1).
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

namespace dca::calibration {

struct LinearFit {
  double slope = 0, intercept = 0, r2 = 0;
  double slope_stderr = 0, intercept_stderr = 0;
  std::size_t n = 0;
  // x for a given y; empty when the line is flat.
  std::optional<double> invert(double y) const;
};

// Throws std::invalid_argument for fewer than two points, mismatched sizes,
// non-finite values or all-equal x.
LinearFit fit_linear(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace dca::calibration

namespace dca::calibration {

// x at which the piecewise-linear curve through (x, y) reaches `target`, for a
// strictly increasing y sorted by x; empty when target lies outside [y0, yn] or
// y is not strictly increasing. Used where a straight line is a poor model of a
// measured calibration curve but the curve is monotone.
std::optional<double> monotone_inverse(const std::vector<double>& x, const std::vector<double>& y,
                                       double target);
// The same for points in any order (sorted by x first).
std::optional<double> monotone_inverse_of_points(const std::vector<double>& x,
                                                 const std::vector<double>& y, double target);

}  // namespace dca::calibration
