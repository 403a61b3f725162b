#include "calibration/inversion.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dca::calibration {

double curve_misfit(const std::vector<LabPoint>& lab, const CurveModel& model, double x) {
  double s = 0;
  for (const auto& p : lab) {
    const double th = model(p.ca, x);
    // A model without an angle there (beyond 180 deg) is penalised, not skipped,
    // so the optimiser cannot escape into it.
    const double r = std::isfinite(th) ? th - p.theta_d : 180.0;
    const double w = p.sigma > 0 ? 1.0 / p.sigma : 1.0;
    s += w * w * r * r;
  }
  return s / lab.size();
}

InversionResult invert_parameter(const std::vector<LabPoint>& lab, const CurveModel& model,
                                 double value_lo, double value_hi) {
  if (lab.empty()) throw std::invalid_argument("the lab curve has no points");
  if (!(value_lo >= 0 && value_hi > value_lo && std::isfinite(value_hi)))
    throw std::invalid_argument("parameter bounds: need 0 <= lo < hi");
  InversionResult res;
  auto f = [&](double x) {
    ++res.evaluations;
    return curve_misfit(lab, model, x);
  };
  using Fn = decltype(f);
  auto thunk = [](const std::vector<double>& x, std::vector<double>&, void* data) {
    return (*static_cast<Fn*>(data))(x[0]);
  };
  std::vector<double> x{0.5 * (value_lo + value_hi)};
  double best = 0;
  {
    nlopt::opt g(nlopt::GN_DIRECT_L, 1);
    g.set_lower_bounds(value_lo);
    g.set_upper_bounds(value_hi);
    g.set_min_objective(thunk, &f);
    g.set_maxeval(200);
    g.set_xtol_rel(1e-4);
    g.optimize(x, best);
  }
  {
    nlopt::opt l(nlopt::LN_BOBYQA, 1);
    l.set_lower_bounds(value_lo);
    l.set_upper_bounds(value_hi);
    l.set_min_objective(thunk, &f);
    l.set_xtol_rel(1e-10);
    l.set_initial_step((value_hi - value_lo) * 1e-3);
    l.set_maxeval(500);
    l.optimize(x, best);
  }
  res.value = x[0];
  res.misfit = best;
  const double span = value_hi - value_lo;
  res.at_bound = x[0] - value_lo < 1e-6 * span || value_hi - x[0] < 1e-6 * span;
  // chi^2 = n misfit when the lab gives sigmas; otherwise scale to a reduced
  // chi^2 of 1 at the best point.
  const bool sigmas =
      std::all_of(lab.begin(), lab.end(), [](const LabPoint& p) { return p.sigma > 0; });
  const double n = static_cast<double>(lab.size());
  const double scale = sigmas ? n : (n > 1 && best > 0 ? (n - 1) / best : n);
  const double level = best * scale + 1.0;
  auto chi2 = [&](double e) { return f(e) * scale; };
  auto edge = [&](double inside, double outside) {
    if (chi2(outside) <= level) return outside;  // the interval reaches the bound
    for (int k = 0; k < 60; ++k) {
      const double m = 0.5 * (inside + outside);
      (chi2(m) <= level ? inside : outside) = m;
    }
    return 0.5 * (inside + outside);
  };
  res.lo = edge(x[0], value_lo);
  res.hi = edge(x[0], value_hi);
  return res;
}

}  // namespace dca::calibration
