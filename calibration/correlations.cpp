#include "calibration/correlations.hpp"

#include <cmath>
#include <numbers>

namespace dca::calibration {
namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}

double theta_from_x(double x, double theta_s_deg) {
  const double cs = std::cos(theta_s_deg * kDeg);
  const double c = cs - x * (1 + cs);
  if (!(c >= -1 && c <= 1)) return std::nan("");
  return std::acos(c) / kDeg;
}

double jiang_1979(double ca, double theta_s_deg) {
  return theta_from_x(std::tanh(4.96 * std::pow(ca, 0.702)), theta_s_deg);
}

double bracke_1989(double ca, double theta_s_deg) {
  return theta_from_x(2.0 * std::pow(ca, 0.5), theta_s_deg);
}

double seebergh_berg_1992(double ca, double theta_s_deg) {
  const double x = ca > 1e-3 ? 2.24 * std::pow(ca, 0.54) : 4.47 * std::pow(ca, 0.42);
  return theta_from_x(x, theta_s_deg);
}

double cox_voinov(double ca, double theta_s_deg, double ln_L_over_Ls) {
  const double ts = theta_s_deg * kDeg;
  const double t3 = ts * ts * ts + 9.0 * ca * ln_L_over_Ls;
  if (!(t3 >= 0)) return std::nan("");
  const double t = std::cbrt(t3) / kDeg;
  return t <= 180 ? t : std::nan("");
}

}  // namespace dca::calibration
