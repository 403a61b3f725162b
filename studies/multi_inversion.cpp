#include "studies/multi_inversion.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "calibration/pchip.hpp"

namespace dca::studies {
namespace {

bool same(double a, double b) {
  return std::abs(a - b) <= 1e-12 * std::max(1.0, std::abs(a));
}

// q over the grid at x, interpolated along axis `dim` from the values at its
// nodes, each interpolated over the axes after it (offset: the row-major
// index of the axes before).
double grid_interp(const std::vector<std::vector<double>>& axes, const std::vector<FitNode>& nodes,
                   const std::function<double(const FitNode&)>& q, const std::vector<double>& x,
                   std::size_t dim, std::size_t offset) {
  if (dim == axes.size()) return q(nodes[offset]);
  const auto& ax = axes[dim];
  std::vector<double> y(ax.size());
  for (std::size_t i = 0; i < ax.size(); ++i)
    y[i] = grid_interp(axes, nodes, q, x, dim + 1, offset * ax.size() + i);
  const auto [k, f] = calibration::pchip_interval(ax, x[dim]);
  return calibration::pchip(ax, y, k, f);
}

// --study may name several studies, comma-separated (a grid swept in parts).
std::vector<std::string> study_names(const std::optional<std::string>& study) {
  std::vector<std::string> out;
  if (study)
    for (std::size_t at = 0; at <= study->size();) {
      const std::size_t end = std::min(study->find(',', at), study->size());
      out.push_back(study->substr(at, end - at));
      at = end + 1;
    }
  return out;
}

bool in_studies(const std::vector<std::string>& studies, const FitNode& n) {
  return studies.empty() || std::find(studies.begin(), studies.end(), n.study) != studies.end();
}

}  // namespace

Lever lever(const std::string& name) {
  if (name == "zeta") return {name, "forces.contact_line_friction.zeta", "zeta", "Pa s"};
  if (name == "slip_length")
    return {name, "forces.laminar_viscosity.slip_length", "slip length", "m"};
  if (name == "theta_r") return {name, "forces.contact_line_pinning.theta_r", "theta_r", "deg"};
  if (name == "theta_a") return {name, "forces.contact_line_pinning.theta_a", "theta_a", "deg"};
  if (name == "eta_star") return {name, "forces.interfacial_viscosity.eta_star", "eta*", "Pa s"};
  throw std::invalid_argument("--param: '" + name +
                              "'; allowed eta_star, zeta, slip_length, theta_r, theta_a");
}

double GridSurrogate::theta(const std::string& direction, double ca,
                            const std::vector<double>& x) const {
  const auto it = nodes.find(direction);
  if (it == nodes.end() || x.size() != axes.size()) return std::nan("");
  for (std::size_t k = 0; k < axes.size(); ++k)
    if (x[k] < axes[k].front() - 1e-15 * std::max(1.0, std::abs(axes[k].front())) ||
        x[k] > axes[k].back() + 1e-15 * std::max(1.0, std::abs(axes[k].back())))
      return std::nan("");
  const auto& n = it->second;
  auto at = [&](const std::function<double(const FitNode&)>& q) {
    return grid_interp(axes, n, q, x, 0, 0);
  };
  const double ts = at([](const FitNode& f) { return f.theta_s; });
  if (ca < at([](const FitNode& f) { return f.ca_min; })) return ts;
  const double lnA = at([](const FitNode& f) { return std::log(f.A); });
  const double B = at([](const FitNode& f) { return f.B; });
  constexpr double kDeg = std::numbers::pi / 180.0;
  const double cs = std::cos(ts * kDeg);
  double y = std::exp(lnA) * std::pow(ca, B);
  if (n.front().normalised) y *= 1 + cs;
  const double c = direction == "receding" ? cs + y : cs - y;
  return c >= -1 && c <= 1 ? std::acos(c) / kDeg : std::nan("");
}

std::pair<double, double> GridSurrogate::ca_range(const std::string& direction) const {
  const auto it = nodes.find(direction);
  if (it == nodes.end()) return {0, 0};
  double lo = 0, hi = std::numeric_limits<double>::infinity();
  for (const auto& f : it->second) lo = std::max(lo, f.ca_lo), hi = std::min(hi, f.ca_hi);
  return std::isfinite(hi) && hi > 0 ? std::pair(lo, hi) : std::pair(0.0, 0.0);
}

GridSurrogate grid_surrogate(db::Store& store, const std::vector<std::string>& params,
                             const std::vector<std::string>& directions,
                             const std::optional<std::string>& study) {
  GridSurrogate g;
  for (const auto& p : params) {
    if (std::count(params.begin(), params.end(), p) > 1)
      throw std::invalid_argument("--param: '" + p + "' given twice");
    g.params.push_back(lever(p));
  }
  const auto value_of = [&](const FitNode& n, const std::string& p) {
    const auto it = n.levers.find(p);
    return it == n.levers.end() ? std::nan("") : it->second;
  };
  const auto studies = study_names(study);
  std::optional<FitNode> first;
  std::map<std::string, std::vector<FitNode>> latest;  // per direction, later fits last
  const auto records = store.fits();
  for (const auto& dir : directions) {
    for (const auto& rec : records) {
      auto n = fit_node(store, rec, dir, std::nullopt);
      if (!n || !in_studies(studies, *n)) continue;
      for (const auto& p : params)
        if (!std::isfinite(value_of(*n, p)))
          throw std::invalid_argument("fit " + std::to_string(n->fit_id) + " has no " + p +
                                      " (its scenes lack that force): give --study to invert "
                                      "fits that vary " +
                                      p);
      if (first) {
        if (const auto other = differing_lever(*first, *n, params))
          throw std::invalid_argument(
              "the fits differ in " + *other + ", which is not inverted (fits " +
              std::to_string(first->fit_id) + " and " + std::to_string(n->fit_id) +
              "): add it to --param or give --study");
      } else {
        first = n;
      }
      latest[dir].push_back(*n);
    }
    if (latest[dir].empty())
      throw std::invalid_argument("the store holds no " + dir + " power-law fits" +
                                  (study ? " of study '" + *study + "'" : std::string()) +
                                  ": run the sweep and dca fit first");
  }
  g.axes.resize(params.size());
  for (std::size_t k = 0; k < params.size(); ++k) {
    for (const auto& [dir, fits] : latest)
      for (const auto& n : fits) {
        const double v = value_of(n, params[k]);
        if (std::none_of(g.axes[k].begin(), g.axes[k].end(), [&](double a) { return same(a, v); }))
          g.axes[k].push_back(v);
      }
    std::sort(g.axes[k].begin(), g.axes[k].end());
    if (g.axes[k].size() < 2)
      throw std::invalid_argument("the fits have one value of " + params[k] +
                                  "; the surrogate needs 2: sweep it first");
  }
  std::size_t total = 1;
  for (const auto& a : g.axes) total *= a.size();
  for (auto& [dir, fits] : latest) {
    std::vector<std::optional<FitNode>> grid(total);
    for (const auto& n : fits) {
      std::size_t idx = 0;
      for (std::size_t k = 0; k < params.size(); ++k) {
        const auto& ax = g.axes[k];
        const auto i = std::find_if(ax.begin(), ax.end(),
                                    [&](double a) { return same(a, value_of(n, params[k])); }) -
                       ax.begin();
        idx = idx * ax.size() + static_cast<std::size_t>(i);
      }
      grid[idx] = n;  // the latest fit of a grid point replaces earlier ones
    }
    auto& out = g.nodes[dir];
    for (std::size_t idx = 0; idx < total; ++idx) {
      if (grid[idx]) {
        out.push_back(*grid[idx]);
        continue;
      }
      std::string where;
      for (std::size_t k = params.size(), r = idx; k-- > 0;) {
        const auto& ax = g.axes[k];
        char buf[64];
        std::snprintf(buf, sizeof buf, "%s %s = %g", k ? "," : "", params[k].c_str(),
                      ax[r % ax.size()]);
        where = buf + where;
        r /= ax.size();
      }
      throw std::invalid_argument("no " + dir + " fit at" + where +
                                  ": the surrogate needs every combination of the fitted values "
                                  "(a tensor grid); sweep it and dca fit");
    }
  }
  // One form over the grid (earlier fits of a point in the other form are superseded).
  const FitNode& f0 = g.nodes.begin()->second.front();
  for (const auto& [dir, nodes] : g.nodes)
    for (const auto& n : nodes)
      if (n.normalised != f0.normalised)
        throw std::invalid_argument("the grid's fits mix the plain and the normalised form (fits " +
                                    std::to_string(f0.fit_id) + " and " + std::to_string(n.fit_id) +
                                    "): refit one way");
  for (const char* k : kFitLevers)
    if (std::find(params.begin(), params.end(), k) == params.end())
      if (const auto it = first->levers.find(k); it != first->levers.end()) g.held[k] = it->second;
  return g;
}

bool fits_record_lever(db::Store& store, const std::string& lever,
                       const std::optional<std::string>& study) {
  const auto studies = study_names(study);
  const auto records = store.fits();
  for (const char* dir : {"advancing", "receding"})
    for (const auto& rec : records)
      if (const auto n = fit_node(store, rec, dir, std::nullopt);
          n && in_studies(studies, *n) && n->levers.count(lever))
        return true;
  return false;
}

calibration::MultiInversionResult invert_grid(const std::vector<calibration::LabPoint>& lab,
                                              const GridSurrogate& g) {
  std::vector<double> lo, hi;
  for (const auto& a : g.axes) lo.push_back(a.front()), hi.push_back(a.back());
  const auto model = [&](const calibration::LabPoint& p, const std::vector<double>& x) {
    return g.theta(p.direction, p.ca, x);
  };
  return calibration::invert_parameters(lab, model, lo, hi);
}

}  // namespace dca::studies
