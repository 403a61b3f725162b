// Ordinary least squares (calibration/linear_fit.hpp): exact and noisy data,
// inversion, and bad inputs.
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "calibration/linear_fit.hpp"

using dca::calibration::fit_linear;

TEST_CASE("fit_linear: exact line is recovered", "[calibration]") {
  // gamma(alpha1)-like data: y = 516.6 x + 0.045 at the paper's alpha1 values.
  const std::vector<double> x = {2.0e-5, 1.0e-4, 2.5e-4, 3.5e-4, 4.5e-4, 5.42e-4};
  std::vector<double> y;
  for (double xi : x) y.push_back(516.6 * xi + 0.045);
  const auto f = fit_linear(x, y);
  // Only rounding in the data and the sums (~10 ulp): 1e-12 relative.
  CHECK(f.slope == Approx(516.6).epsilon(1e-12));
  CHECK(f.intercept == Approx(0.045).epsilon(1e-11));
  CHECK(f.r2 == Approx(1.0).epsilon(1e-14));
  CHECK(f.n == x.size());
  // Residuals are round-off: standard errors tiny compared with the values.
  CHECK(f.slope_stderr <= 1e-12 * 516.6);
  CHECK(f.intercept_stderr <= 1e-12);
  // invert() gives x back for a y on the line (round-off only).
  CHECK(*f.invert(0.28) == Approx((0.28 - 0.045) / 516.6).epsilon(1e-12));
  CHECK(*f.invert(516.6 * 3e-4 + 0.045) == Approx(3e-4).epsilon(1e-11));
}

TEST_CASE("fit_linear: two points give the line through them", "[calibration]") {
  const auto f = fit_linear({1.0, 3.0}, {2.0, -2.0});
  CHECK(f.slope == Approx(-2.0).epsilon(1e-15));
  CHECK(f.intercept == Approx(4.0).epsilon(1e-15));
  CHECK(f.r2 == Approx(1.0).epsilon(1e-15));
  CHECK(f.slope_stderr == 0.0);  // undefined with no degree of freedom: left at 0
}

TEST_CASE("fit_linear: noisy data against an independent least-squares solve", "[calibration]") {
  std::mt19937 rng(20240521);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<double> x, y;
  const int n = 200;
  for (int i = 0; i < n; ++i) {
    x.push_back(0.5 + 0.01 * i);
    y.push_back(3.0 * x.back() - 1.0 + noise(rng));
  }
  const auto f = fit_linear(x, y);
  // Independent solve: QR of the design matrix [x 1].
  Eigen::MatrixXd A(n, 2);
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i) A(i, 0) = x[i], A(i, 1) = 1.0, b(i) = y[i];
  const Eigen::Vector2d c = A.colPivHouseholderQr().solve(b);
  const Eigen::VectorXd res = b - A * c;
  const double ss_res = res.squaredNorm(), ybar = b.mean();
  const double ss_tot = (b.array() - ybar).square().sum();
  // The same estimator by two algorithms: agreement to conditioning x round-off,
  // cond([x 1]) ~ 10 here, so 1e-10 relative.
  CHECK(f.slope == Approx(c(0)).epsilon(1e-10));
  CHECK(f.intercept == Approx(c(1)).epsilon(1e-10));
  CHECK(f.r2 == Approx(1.0 - ss_res / ss_tot).epsilon(1e-10));
  // Standard errors: sigma^2 (A^T A)^{-1} with sigma^2 = ss_res / (n - 2).
  const Eigen::Matrix2d cov = (A.transpose() * A).inverse() * (ss_res / (n - 2));
  CHECK(f.slope_stderr == Approx(std::sqrt(cov(0, 0))).epsilon(1e-8));
  CHECK(f.intercept_stderr == Approx(std::sqrt(cov(1, 1))).epsilon(1e-8));
  // Statistics: the true slope lies within 4 standard errors (a 6e-5 two-sided
  // chance to fail for a random seed; the seed is fixed, so the test is
  // deterministic), and the standard error is near its expectation
  // sigma / sqrt(Sxx) = 0.01 / sqrt(n var(x)) within 20% (its relative spread is
  // 1/sqrt(2(n - 2)) = 5%, so 20% is 4 sigma).
  CHECK(std::abs(f.slope - 3.0) < 4 * f.slope_stderr);
  double sxx = 0, mx = 0;
  for (double xi : x) mx += xi / n;
  for (double xi : x) sxx += (xi - mx) * (xi - mx);
  CHECK(f.slope_stderr == Approx(0.01 / std::sqrt(sxx)).epsilon(0.2));
  CHECK(f.r2 > 0.99);
  CHECK(f.r2 < 1.0);
}

TEST_CASE("fit_linear: a flat line cannot be inverted", "[calibration]") {
  const auto f = fit_linear({1.0, 2.0, 3.0}, {5.0, 5.0, 5.0});
  CHECK(f.slope == 0.0);
  CHECK(f.intercept == 5.0);
  CHECK_FALSE(f.invert(5.0).has_value());
}

TEST_CASE("fit_linear: bad inputs throw invalid_argument", "[calibration]") {
  const double nan = std::numeric_limits<double>::quiet_NaN(),
               inf = std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS(fit_linear({1.0, 2.0}, {1.0}), std::invalid_argument);  // sizes differ
  CHECK_THROWS_AS(fit_linear({}, {}), std::invalid_argument);             // no points
  CHECK_THROWS_AS(fit_linear({1.0}, {1.0}), std::invalid_argument);       // one point
  CHECK_THROWS_AS(fit_linear({1.0, 2.0, nan}, {1.0, 2.0, 3.0}), std::invalid_argument);
  CHECK_THROWS_AS(fit_linear({1.0, 2.0, 3.0}, {1.0, inf, 3.0}), std::invalid_argument);
  CHECK_THROWS_AS(fit_linear({2.0, 2.0, 2.0}, {1.0, 2.0, 3.0}),
                  std::invalid_argument);  // all x equal
}

TEST_CASE("monotone_inverse: interpolates inside the measured range only", "[fit]") {
  const std::vector<double> x = {1, 2, 4}, y = {10, 20, 25};
  REQUIRE(dca::calibration::monotone_inverse(x, y, 15));
  CHECK(*dca::calibration::monotone_inverse(x, y, 15) == Approx(1.5).epsilon(1e-14));
  CHECK(*dca::calibration::monotone_inverse(x, y, 22.5) == Approx(3.0).epsilon(1e-14));
  CHECK_FALSE(dca::calibration::monotone_inverse(x, y, 9));                    // below the range
  CHECK_FALSE(dca::calibration::monotone_inverse(x, y, 26));                   // above the range
  CHECK_FALSE(dca::calibration::monotone_inverse({1, 2, 3}, {1, 3, 2}, 2.5));  // not monotone
}
