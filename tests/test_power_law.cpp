// Power-law fit |cos theta_d - cos theta_s| = A Ca^B (calibration/power_law_fit)
// on synthetic data, and the empirical correlations (calibration/correlations).
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>

#include "calibration/correlations.hpp"
#include "calibration/power_law_fit.hpp"

using namespace dca::calibration;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Advancing angles on the curve: cos theta_d = cos theta_s - y.
std::vector<AnglePoint> synthetic(double A, double B, double theta_s, double noise_deg,
                                  std::mt19937_64* rng, FitForm form = FitForm::plain) {
  std::vector<AnglePoint> pts;
  std::normal_distribution<double> n(0.0, 1.0);
  const double cs = std::cos(theta_s * kDeg);
  for (int k = 0; k < 12; ++k) {
    const double ca = 1e-4 * std::pow(1e3, k / 11.0);
    double y = A * std::pow(ca, B);
    if (form == FitForm::normalised) y *= 1 + cs;
    double th = std::acos(cs - y) / kDeg;
    if (rng) th += noise_deg * n(*rng);
    pts.push_back({ca, th, noise_deg});
  }
  return pts;
}

}  // namespace

TEST_CASE("PowerLaw: exact synthetic data give A and B back", "[fit]") {
  for (FitSpace space : {FitSpace::linear, FitSpace::log})
    for (FitForm form : {FitForm::plain, FitForm::normalised}) {
      PowerLawOptions o;
      o.theta_s = 69.53;
      o.space = space;
      o.form = form;
      o.ca_min = 0;
      const auto f = fit_power_law(synthetic(1.5, 0.531, 69.53, 0, nullptr, form), o);
      CHECK(f.A == Approx(1.5).epsilon(1e-7));
      CHECK(f.B == Approx(0.531).epsilon(1e-7));
      CHECK(f.n == 12);
      CHECK(f.cor == Approx(1.0).epsilon(1e-9));
      CHECK(f.termination == "converged");
    }
}

TEST_CASE("PowerLaw: points below ca_min are left out and the range is reported", "[fit]") {
  PowerLawOptions o;
  o.theta_s = 60;
  o.ca_min = 1e-3;
  auto pts = synthetic(0.8, 0.4, 60, 0, nullptr);
  pts.push_back({1e-6, 75.0, 0.1});  // far off the curve, but below the threshold
  const auto f = fit_power_law(pts, o);
  CHECK(f.left_out == 5);  // 4 of the 12 are below 1e-3, and the extra one
  CHECK(f.n == 8);
  CHECK(f.ca_lo >= 1e-3);
  CHECK(f.ca_hi == Approx(0.1));
  CHECK(f.A == Approx(0.8).epsilon(1e-6));
}

TEST_CASE(
    "PowerLaw: noisy data give A and B within their errors, and the errors match a "
    "Monte Carlo estimate within 20 %",
    "[fit]") {
  std::mt19937_64 rng(12345);
  PowerLawOptions o;
  o.theta_s = 69.53;
  o.ca_min = 0;
  std::vector<double> as, bs;
  double mean_sa = 0, mean_sb = 0;
  const int trials = 400;
  for (int t = 0; t < trials; ++t) {
    const auto f = fit_power_law(synthetic(1.5, 0.531, 69.53, 0.5, &rng), o);
    as.push_back(f.A), bs.push_back(f.B);
    mean_sa += f.A_stderr / trials, mean_sb += f.B_stderr / trials;
  }
  auto stats = [](const std::vector<double>& v) {
    double m = 0, s = 0;
    for (double x : v) m += x / v.size();
    for (double x : v) s += (x - m) * (x - m) / (v.size() - 1);
    return std::pair{m, std::sqrt(s)};
  };
  const auto [ma, sa] = stats(as);
  const auto [mb, sb] = stats(bs);
  INFO("A " << ma << " +- " << sa << " (Ceres " << mean_sa << "), B " << mb << " +- " << sb
            << " (Ceres " << mean_sb << ")");
  CHECK(std::abs(ma - 1.5) < 3 * sa / std::sqrt(trials) + 0.01 * 1.5);
  CHECK(std::abs(mb - 0.531) < 3 * sb / std::sqrt(trials) + 0.01 * 0.531);
  CHECK(mean_sa == Approx(sa).epsilon(0.2));
  CHECK(mean_sb == Approx(sb).epsilon(0.2));
}

TEST_CASE("PowerLaw: a Huber loss resists one outlier that moves plain least squares", "[fit]") {
  std::mt19937_64 rng(7);
  auto pts = synthetic(1.5, 0.531, 69.53, 0.2, &rng);
  pts[6].theta_d += 15;  // one bad run
  PowerLawOptions o;
  o.theta_s = 69.53;
  o.ca_min = 0;
  const auto plain = fit_power_law(pts, o);
  o.huber = 2.0;  // residuals in units of their sigma
  const auto robust = fit_power_law(pts, o);
  CHECK(std::abs(robust.B - 0.531) < std::abs(plain.B - 0.531));
  CHECK(robust.B == Approx(0.531).epsilon(0.05));
}

TEST_CASE("PowerLaw: bad options and too few points are errors", "[fit]") {
  PowerLawOptions o;
  o.theta_s = 0;
  CHECK_THROWS_WITH(fit_power_law(synthetic(1, 0.5, 60, 0, nullptr), o),
                    Catch::Contains("theta_s"));
  o.theta_s = 60;
  o.ca_min = 0.05;
  CHECK_THROWS_WITH(fit_power_law(synthetic(1, 0.5, 60, 0, nullptr), o),
                    Catch::Contains("usable points"));
  CHECK_THROWS(fit_power_law({{-1e-3, 70, 0}, {1e-3, 70, 0}, {1e-2, 72, 0}}, PowerLawOptions{}));
}

TEST_CASE("Correlations: the published forms at known points", "[fit]") {
  const double ts = 69.53, cs = std::cos(ts * kDeg);
  auto theta = [&](double x) { return std::acos(cs - x * (1 + cs)) / kDeg; };
  CHECK(bracke_1989(0.01, ts) == Approx(theta(0.2)).epsilon(1e-12));
  CHECK(jiang_1979(0.01, ts) == Approx(theta(std::tanh(4.96 * std::pow(0.01, 0.702)))));
  // Seebergh & Berg: each branch on its side of Ca = 1e-3.
  CHECK(seebergh_berg_1992(2e-3, ts) == Approx(theta(2.24 * std::pow(2e-3, 0.54))));
  CHECK(seebergh_berg_1992(5e-4, ts) == Approx(theta(4.47 * std::pow(5e-4, 0.42))));
  // Rate-independent as Ca -> 0; Cox-Voinov with ln(L/Ls) = 0 is theta_s.
  CHECK(jiang_1979(1e-12, ts) == Approx(ts).epsilon(1e-6));
  CHECK(cox_voinov(0.01, ts, 0) == Approx(ts));
  const double t = ts * kDeg;
  CHECK(cox_voinov(0.01, ts, 10) == Approx(std::cbrt(t * t * t + 0.9) / kDeg));
  // Beyond the physical range: NaN, not a wrapped angle.
  CHECK(std::isnan(bracke_1989(1.0, ts)));
}
