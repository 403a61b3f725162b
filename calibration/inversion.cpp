#include "calibration/inversion.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>

namespace dca::calibration {
namespace {

// Without lab sigmas the interval scales the misfit to a reduced chi^2 of 1;
// a model that matches the curve exactly (a power-law correlation against a
// power-law surrogate) would make that scale infinite and the interval a
// point. The scale stops at a residual of 0.1 deg rms: no lab angle is known
// better than that.
constexpr double kMisfitFloor = 0.01;  // deg^2

// What turns a misfit into chi^2: n with the lab sigmas, else the reduced
// chi^2 of 1 at the best point with n - d degrees of freedom.
double chi2_scale(const std::vector<LabPoint>& lab, double best, std::size_t d) {
  const bool sigmas =
      std::all_of(lab.begin(), lab.end(), [](const LabPoint& p) { return p.sigma > 0; });
  const double n = static_cast<double>(lab.size());
  if (sigmas) return n;
  return n > static_cast<double>(d) ? (n - static_cast<double>(d)) / std::max(best, kMisfitFloor)
                                    : n;
}

// Where chi2 crosses level between a point inside the interval and a bound
// (the bound itself when the interval reaches it), by bisection.
template <class Chi2>
double interval_edge(const Chi2& chi2, double level, double inside, double outside,
                     int iterations) {
  if (chi2(outside) <= level) return outside;
  for (int k = 0; k < iterations; ++k) {
    const double m = 0.5 * (inside + outside);
    (chi2(m) <= level ? inside : outside) = m;
  }
  return 0.5 * (inside + outside);
}

}  // namespace

double points_misfit(const std::vector<LabPoint>& lab, const PointModel& model,
                     const std::vector<double>& x) {
  double s = 0;
  for (const auto& p : lab) {
    const double th = model(p, x);
    // A model without an angle there (beyond 180 deg) is penalised, not skipped,
    // so the optimiser cannot escape into it.
    const double r = std::isfinite(th) ? th - p.theta_d : 180.0;
    const double w = p.sigma > 0 ? 1.0 / p.sigma : 1.0;
    s += w * w * r * r;
  }
  return s / lab.size();
}

double curve_misfit(const std::vector<LabPoint>& lab, const CurveModel& model, double x) {
  return points_misfit(
      lab, [&](const LabPoint& p, const std::vector<double>& v) { return model(p.ca, v[0]); }, {x});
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
  const double scale = chi2_scale(lab, best, 1);
  const double level = best * scale + 1.0;
  auto chi2 = [&](double e) { return f(e) * scale; };
  res.lo = interval_edge(chi2, level, x[0], value_lo, 60);
  res.hi = interval_edge(chi2, level, x[0], value_hi, 60);
  return res;
}

namespace {

// min f over the box from x (BOBYQA; x is the result). The free coordinates
// are those not fixed: a profile holds one of them.
double local_min(const std::function<double(const std::vector<double>&)>& f, std::vector<double>& x,
                 const std::vector<double>& lo, const std::vector<double>& hi,
                 std::optional<std::size_t> fixed) {
  std::vector<std::size_t> free;
  for (std::size_t k = 0; k < x.size(); ++k)
    if (!fixed || k != *fixed) free.push_back(k);
  if (free.empty()) return f(x);
  struct Ctx {
    const std::function<double(const std::vector<double>&)>* f;
    std::vector<double>* x;
    const std::vector<std::size_t>* free;
  } ctx{&f, &x, &free};
  auto thunk = [](const std::vector<double>& y, std::vector<double>&, void* data) {
    auto* c = static_cast<Ctx*>(data);
    std::vector<double> full = *c->x;
    for (std::size_t i = 0; i < c->free->size(); ++i) full[(*c->free)[i]] = y[i];
    return (*c->f)(full);
  };
  const auto n = static_cast<unsigned>(free.size());
  std::vector<double> y(n), l(n), h(n), step(n);
  for (std::size_t i = 0; i < n; ++i) {
    y[i] = x[free[i]], l[i] = lo[free[i]], h[i] = hi[free[i]];
    step[i] = (h[i] - l[i]) * 1e-3;
  }
  nlopt::opt o(nlopt::LN_BOBYQA, n);
  o.set_lower_bounds(l);
  o.set_upper_bounds(h);
  o.set_min_objective(thunk, &ctx);
  o.set_xtol_rel(1e-10);
  o.set_initial_step(step);
  o.set_maxeval(500 * static_cast<int>(n));
  double best = 0;
  o.optimize(y, best);
  for (std::size_t i = 0; i < n; ++i) x[free[i]] = y[i];
  return best;
}

}  // namespace

double profile_misfit(const std::vector<LabPoint>& lab, const PointModel& model,
                      const std::vector<double>& lo, const std::vector<double>& hi,
                      std::vector<double> x, std::size_t k) {
  const std::function<double(const std::vector<double>&)> f = [&](const std::vector<double>& y) {
    return points_misfit(lab, model, y);
  };
  return local_min(f, x, lo, hi, k);
}

MultiInversionResult invert_parameters(const std::vector<LabPoint>& lab, const PointModel& model,
                                       const std::vector<double>& lo,
                                       const std::vector<double>& hi) {
  if (lab.empty()) throw std::invalid_argument("the lab curve has no points");
  const std::size_t d = lo.size();
  if (d == 0 || hi.size() != d) throw std::invalid_argument("parameter bounds: one [lo, hi] each");
  for (std::size_t k = 0; k < d; ++k)
    if (!(std::isfinite(lo[k]) && std::isfinite(hi[k]) && hi[k] > lo[k]))
      throw std::invalid_argument("parameter bounds: need lo < hi, both finite");
  if (lab.size() <= d)
    throw std::invalid_argument("the lab curve has " + std::to_string(lab.size()) +
                                " points: more than the " + std::to_string(d) +
                                " parameters are needed");
  MultiInversionResult res;
  const std::function<double(const std::vector<double>&)> f = [&](const std::vector<double>& x) {
    ++res.evaluations;
    return points_misfit(lab, model, x);
  };
  auto thunk = [](const std::vector<double>& x, std::vector<double>&, void* data) {
    return (*static_cast<const std::function<double(const std::vector<double>&)>*>(data))(x);
  };
  std::vector<double> x(d);
  for (std::size_t k = 0; k < d; ++k) x[k] = 0.5 * (lo[k] + hi[k]);
  double best = 0;
  {
    nlopt::opt g(nlopt::GN_DIRECT_L, static_cast<unsigned>(d));
    g.set_lower_bounds(lo);
    g.set_upper_bounds(hi);
    g.set_min_objective(thunk, const_cast<void*>(static_cast<const void*>(&f)));
    g.set_maxeval(200 * static_cast<int>(d * d));
    g.set_xtol_rel(1e-4);
    g.optimize(x, best);
  }
  best = local_min(f, x, lo, hi, std::nullopt);
  res.value = x;
  res.misfit = best;
  const double scale = chi2_scale(lab, best, d);
  const double level = best * scale + 1.0;
  res.lo.resize(d);
  res.hi.resize(d);
  res.at_bound.resize(d);
  for (std::size_t k = 0; k < d; ++k) {
    const double span = hi[k] - lo[k];
    res.at_bound[k] = x[k] - lo[k] < 1e-6 * span || hi[k] - x[k] < 1e-6 * span;
    // The profile at value v of parameter k: the others re-optimised from the best.
    auto chi2 = [&](double v) {
      std::vector<double> y = x;
      y[k] = v;
      return local_min(f, y, lo, hi, k) * scale;
    };
    res.lo[k] = interval_edge(chi2, level, x[k], lo[k], 40);
    res.hi[k] = interval_edge(chi2, level, x[k], hi[k], 40);
  }
  return res;
}

}  // namespace dca::calibration
