#include "calibration/power_law_fit.hpp"

#include <ceres/ceres.h>

#include <algorithm>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace dca::calibration {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Parameters p = (ln A, B): A stays positive without a bound.
struct LinearResidual {
  double ca, y, w;
  template <class T>
  bool operator()(const T* p, T* r) const {
    r[0] = T(w) * (exp(p[0] + p[1] * T(std::log(ca))) - T(y));
    return true;
  }
};
struct LogResidual {
  double ca, y;
  template <class T>
  bool operator()(const T* p, T* r) const {
    r[0] = p[0] + p[1] * T(std::log(ca)) - T(std::log(y));
    return true;
  }
};

}  // namespace

double power_law_y(double theta_d_deg, double theta_s_deg, FitForm form) {
  const double cs = std::cos(theta_s_deg * kDeg);
  const double y = std::abs(std::cos(theta_d_deg * kDeg) - cs);
  return form == FitForm::normalised ? y / (1 + cs) : y;
}

PowerLawFit fit_power_law(const std::vector<AnglePoint>& points, const PowerLawOptions& opt) {
  if (!(opt.theta_s > 0 && opt.theta_s < 180))
    throw std::invalid_argument("theta_s: allowed (0, 180) degrees");
  if (!(opt.ca_min >= 0) || !std::isfinite(opt.ca_min))
    throw std::invalid_argument("ca_min: allowed [0, inf)");
  if (!(opt.sigma_floor >= 0) || !std::isfinite(opt.sigma_floor))
    throw std::invalid_argument("sigma_floor: allowed [0, inf) degrees");
  if (!(opt.huber >= 0) || !std::isfinite(opt.huber))
    throw std::invalid_argument("huber: allowed [0, inf) (0 = plain least squares)");
  PowerLawFit fit;
  fit.ca_min = opt.ca_min;
  fit.sigma_floor = opt.sigma_floor;
  fit.form = opt.form == FitForm::plain ? "plain" : "normalised";
  fit.space = opt.space == FitSpace::linear ? "linear" : "log";
  struct Used {
    double ca, y, sigma;
  };
  std::vector<Used> used;
  bool any_sigma = false;
  for (const auto& p : points) {
    if (!(p.ca > 0) || !std::isfinite(p.ca) || !std::isfinite(p.theta_d))
      throw std::invalid_argument("a point has Ca <= 0 or a non-finite value");
    const double y = power_law_y(p.theta_d, opt.theta_s, opt.form);
    if (p.ca < opt.ca_min || (opt.space == FitSpace::log && !(y > 0))) {
      ++fit.left_out;
      continue;
    }
    const double st = std::hypot(p.theta_std, opt.sigma_floor);
    double sigma = std::abs(std::sin(p.theta_d * kDeg)) * st * kDeg;
    if (opt.form == FitForm::normalised) sigma /= 1 + std::cos(opt.theta_s * kDeg);
    any_sigma = any_sigma || sigma > 0;
    used.push_back({p.ca, y, sigma});
  }
  if (used.size() < 3)
    throw std::invalid_argument("power-law fit: " + std::to_string(used.size()) +
                                " usable points (Ca >= ca_min" +
                                (opt.space == FitSpace::log ? ", y > 0" : "") + "); need 3");
  // Weights: 1/sigma where known; a point without an error gets the median sigma.
  std::vector<double> sig;
  for (const auto& u : used)
    if (u.sigma > 0) sig.push_back(u.sigma);
  std::sort(sig.begin(), sig.end());
  const double fallback = sig.empty() ? 1.0 : sig[sig.size() / 2];

  // Start from the log-log line through the points with y > 0.
  double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  std::size_t m = 0;
  for (const auto& u : used)
    if (u.y > 0) {
      const double lx = std::log(u.ca), ly = std::log(u.y);
      sx += lx, sy += ly, sxx += lx * lx, sxy += lx * ly, syy += ly * ly, ++m;
    }
  double p[2] = {std::log(0.1), 0.5};
  if (m >= 2 && m * sxx - sx * sx > 0) {
    p[1] = (m * sxy - sx * sy) / (m * sxx - sx * sx);
    p[0] = (sy - p[1] * sx) / m;
    const double den = std::sqrt((m * sxx - sx * sx) * (m * syy - sy * sy));
    fit.cor = den > 0 ? (m * sxy - sx * sy) / den : 0;
  }

  ceres::Problem problem;
  for (const auto& u : used) {
    ceres::CostFunction* cost =
        opt.space == FitSpace::linear
            ? static_cast<ceres::CostFunction*>(
                  new ceres::AutoDiffCostFunction<LinearResidual, 1, 2>(new LinearResidual{
                      u.ca, u.y, any_sigma ? 1.0 / (u.sigma > 0 ? u.sigma : fallback) : 1.0}))
            : new ceres::AutoDiffCostFunction<LogResidual, 1, 2>(new LogResidual{u.ca, u.y});
    problem.AddResidualBlock(cost, opt.huber > 0 ? new ceres::HuberLoss(opt.huber) : nullptr, p);
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = 200;
  so.function_tolerance = 1e-14;
  so.parameter_tolerance = 1e-14;
  so.gradient_tolerance = 1e-16;
  so.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  fit.termination = summary.IsSolutionUsable() ? "converged" : summary.message;
  fit.A = std::exp(p[0]);
  fit.B = p[1];
  fit.n = used.size();
  fit.ca_lo = used.front().ca, fit.ca_hi = used.front().ca;
  double rss = 0;
  for (const auto& u : used) {
    fit.ca_lo = std::min(fit.ca_lo, u.ca), fit.ca_hi = std::max(fit.ca_hi, u.ca);
    const double model = fit.A * std::pow(u.ca, fit.B);
    const double r =
        opt.space == FitSpace::linear
            ? (any_sigma ? 1.0 / (u.sigma > 0 ? u.sigma : fallback) : 1.0) * (model - u.y)
            : std::log(model) - std::log(u.y);
    rss += r * r;
  }
  fit.rms = std::sqrt(rss / used.size());
  // Ceres' covariance is (J^T J)^-1 for the residuals as given; scaled by the
  // reduced chi^2, so the errors hold whether the weights are absolute or only
  // relative (as with unit weights).
  ceres::Covariance::Options co;
  ceres::Covariance cov(co);
  std::vector<std::pair<const double*, const double*>> blocks{{p, p}};
  if (used.size() > 2 && cov.Compute(blocks, &problem)) {
    double c[4];
    cov.GetCovarianceBlock(p, p, c);
    const double s2 = rss / (used.size() - 2);
    fit.A_stderr = fit.A * std::sqrt(std::max(c[0] * s2, 0.0));  // d A = A d(ln A)
    fit.B_stderr = std::sqrt(std::max(c[3] * s2, 0.0));
    fit.cov_AB = fit.A * c[1] * s2;
  } else {
    fit.A_stderr = fit.B_stderr = std::nan("");
  }
  return fit;
}

}  // namespace dca::calibration
