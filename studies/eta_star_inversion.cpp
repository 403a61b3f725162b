#include "studies/eta_star_inversion.hpp"

#include "calibration/pchip.hpp"
#include "core/scene_io/aliases.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <stdexcept>

using nlohmann::json;

namespace dca::studies {

namespace {

double number_or(const json& j, const char* key, double fallback) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : fallback;
}

}  // namespace

void set_eq18_from_run(db::Store& store, std::int64_t run_id, FitNode& n) {
  const auto r = store.run(run_id);
  if (!r) return;
  const json s = json::parse(r->scene_json, nullptr, false);
  n.eta = s["material"]["eta"].get<double>();
  n.L0 = s["resolution"]["L0"].get<double>();
  if (s["forces"].contains("interfacial_viscosity"))
    n.area_over_L0 = s["forces"]["interfacial_viscosity"].value("area_over_L0", 1.0);
}

InvertParam invert_param(const std::string& name) {
  if (name == "eta_star") return {name, core::expand_alias(name), "eta*", "zeta"};
  if (name == "zeta") return {name, core::expand_alias(name), "zeta", "eta_star"};
  throw std::invalid_argument("--param: '" + name + "'; allowed eta_star, slip_length, zeta");
}

std::optional<std::string> differing_lever(const FitNode& a, const FitNode& b,
                                           const std::vector<std::string>& except) {
  auto skip = [&](const std::string& k) {
    return std::find(except.begin(), except.end(), k) != except.end();
  };
  for (const char* k : kFitLevers) {
    if (skip(k)) continue;
    const auto ia = a.levers.find(k), ib = b.levers.find(k);
    if ((ia == a.levers.end()) != (ib == b.levers.end())) return k;
    if (ia != a.levers.end() &&
        std::abs(ia->second - ib->second) > 1e-12 * std::max(1.0, std::abs(ia->second)))
      return k;
  }
  return std::nullopt;
}

std::optional<FitNode> fit_node(db::Store& store, const db::ResultRecord& rec,
                                const std::string& direction,
                                const std::optional<std::string>& study) {
  if (rec.kind != "power_law") return std::nullopt;
  const json j = json::parse(rec.result_json, nullptr, false);
  if (!j.is_object() || j.value("direction", "") != direction || !j.contains("A") ||
      !j["A"].is_number())
    return std::nullopt;
  if (study && j.value("study", "") != *study) return std::nullopt;
  FitNode n;
  n.eta_star = number_or(j, "eta_star", 0.0);
  n.zeta = number_or(j, "zeta", 0.0);  // fits from before the friction have none
  for (const char* k : kFitLevers)
    if (j.contains(k) && j[k].is_number()) n.levers[k] = j[k].get<double>();
  n.levers["eta_star"] = n.eta_star;
  n.levers["zeta"] = n.zeta;
  n.A = j["A"].get<double>();
  n.B = j["B"].get<double>();
  n.theta_s = j["theta_s"].get<double>();
  n.ca_min = number_or(j, "ca_min", 0.0);
  n.ca_lo = number_or(j, "ca_lo", 0.0);
  n.ca_hi = number_or(j, "ca_hi", 0.0);
  n.normalised = j.value("form", "plain") == "normalised";
  n.options.form = n.normalised ? calibration::FitForm::normalised : calibration::FitForm::plain;
  n.options.space = j.value("space", "linear") == "log" ? calibration::FitSpace::log
                                                        : calibration::FitSpace::linear;
  n.options.ca_min = n.ca_min;
  n.options.sigma_floor = number_or(j, "sigma_floor", 0.0);
  n.options.huber = number_or(j, "huber", 0.0);  // null: no robust loss
  n.study = j.value("study", "");
  n.fit_id = rec.id;
  if (!rec.run_ids.empty()) set_eq18_from_run(store, rec.run_ids.front(), n);
  return n;
}

std::vector<FitNode> surrogate_nodes(db::Store& store, const std::string& direction,
                                     const std::optional<std::string>& study,
                                     const InvertParam& param) {
  std::map<double, FitNode> latest;  // fits() is in id order: later ones replace
  for (const auto& rec : store.fits()) {
    auto parsed = fit_node(store, rec, direction, study);
    if (!parsed) continue;
    FitNode& n = *parsed;
    n.value = param.of(n);
    // One family: a surrogate in zeta through fits at different eta* (or
    // slip length, ...) would read the other lever's effect as this one's.
    if (!latest.empty()) {
      const FitNode& f0 = latest.begin()->second;
      if (const auto other = differing_lever(f0, n, {param.name}))
        throw std::invalid_argument("the " + direction + " fits differ in " + *other +
                                    " as well as in " + param.name + " (fits " +
                                    std::to_string(f0.fit_id) + " and " + std::to_string(n.fit_id) +
                                    "): give --study to invert one family");
    }
    latest[n.value] = n;
  }
  std::vector<FitNode> out;
  for (const auto& [e, n] : latest) out.push_back(n);
  return out;
}

namespace {

// v(node) interpolated in the parameter (calibration/pchip.hpp) on the
// interval [k, k + 1] at fraction f.
template <class V>
double pchip(const std::vector<FitNode>& n, std::size_t k, double f, V v) {
  std::vector<double> x, y;
  for (const auto& node : n) x.push_back(node.value), y.push_back(v(node));
  return calibration::pchip(x, y, k, f);
}

}  // namespace

double surrogate_theta(const std::vector<FitNode>& nodes, double ca, double x,
                       const std::string& direction) {
  if (nodes.empty() || x < nodes.front().value - 1e-15 || x > nodes.back().value + 1e-15)
    return std::nan("");
  std::size_t k = 0;
  while (k + 2 < nodes.size() && x > nodes[k + 1].value) ++k;
  const FitNode& a = nodes[k];
  const FitNode& b = nodes.size() > 1 ? nodes[k + 1] : nodes[k];
  const double f = b.value > a.value ? (x - a.value) / (b.value - a.value) : 0;
  const double lnA = pchip(nodes, k, f, [](const FitNode& n) { return std::log(n.A); });
  const double B = pchip(nodes, k, f, [](const FitNode& n) { return n.B; });
  const double ts = pchip(nodes, k, f, [](const FitNode& n) { return n.theta_s; });
  const double ca_min = (1 - f) * a.ca_min + f * b.ca_min;
  constexpr double kDeg = std::numbers::pi / 180.0;
  if (ca < ca_min) return ts;
  const double cs = std::cos(ts * kDeg);
  double y = std::exp(lnA) * std::pow(ca, B);
  if (a.normalised) y *= 1 + cs;
  const double c = direction == "receding" ? cs + y : cs - y;
  return c >= -1 && c <= 1 ? std::acos(c) / kDeg : std::nan("");
}

calibration::InversionResult invert_surrogate(const std::vector<calibration::LabPoint>& lab,
                                              const std::vector<FitNode>& nodes,
                                              const std::string& direction) {
  const auto model = [&](double ca, double e) { return surrogate_theta(nodes, ca, e, direction); };
  return calibration::invert_parameter(lab, model, nodes.front().value, nodes.back().value);
}

double node_misfit(const std::vector<calibration::LabPoint>& lab, const FitNode& node,
                   const std::string& direction) {
  const std::vector<FitNode> one{node};
  const auto model = [&](double ca, double e) { return surrogate_theta(one, ca, e, direction); };
  return calibration::curve_misfit(lab, model, node.value);
}

namespace {

template <class... T>
std::string fmt(const char* f, T... v) {
  char buf[200];
  std::snprintf(buf, sizeof buf, f, v...);
  return buf;
}

}  // namespace

RefinedInversion refine_inversion(const std::vector<calibration::LabPoint>& lab,
                                  std::vector<FitNode> nodes, const std::string& direction,
                                  const SimulateAt& simulate, const RefineOptions& opt) {
  if (nodes.size() < 2)
    throw std::invalid_argument("refinement needs at least 2 fitted " + opt.label +
                                " to start from");
  std::sort(nodes.begin(), nodes.end(),
            [](const FitNode& a, const FitNode& b) { return a.value < b.value; });
  const char* L = opt.label.c_str();
  if (!(opt.value_lo >= 0 && opt.value_lo <= nodes.front().value &&
        opt.value_hi >= nodes.back().value && std::isfinite(opt.value_hi)))
    throw std::invalid_argument(
        fmt("%s bounds: the allowed range must contain the fitted values [%g, %g] Pa s", L,
            nodes.front().value, nodes.back().value));
  if (opt.max_simulations < 0) throw std::invalid_argument("refinement cap must be >= 0");
  const double range = opt.value_hi - opt.value_lo;
  // "At" a value: within value_rel_tol of it, and never finer than 1e-4 of the range.
  const auto tol_at = [&](double e) { return std::max(opt.value_rel_tol * e, 1e-4 * range); };
  RefinedInversion out;
  out.inv = invert_surrogate(lab, nodes, direction);
  out.stop_reason = "the cap of " + std::to_string(opt.max_simulations) + " simulations";
  while (static_cast<int>(out.steps.size()) < opt.max_simulations) {
    const double lo_n = nodes.front().value, hi_n = nodes.back().value;
    const double span = hi_n - lo_n, best = out.inv.value, tol = tol_at(best);
    RefineStep st;
    bool extend = false;
    // Outside the data: the interval (or the best) reaches the lowest or the
    // highest simulated value, and the allowed range goes on beyond it, so the
    // lab curve does not exclude what no simulation has seen.
    const bool open_lo = out.inv.lo - lo_n <= tol && lo_n - opt.value_lo > tol;
    const bool open_hi = hi_n - out.inv.hi <= tol && opt.value_hi - hi_n > tol;
    if (open_lo && (!open_hi || best - lo_n <= hi_n - best)) {
      st.value = std::max(opt.value_lo, lo_n - span);
      st.reason =
          fmt("outside the data: the interval reaches the lowest simulated %s (%g)", L, lo_n);
      extend = true;
    } else if (open_hi) {
      // At least double it: the parameters act slowly, small steps waste runs.
      st.value = std::min(opt.value_hi, hi_n + std::max(span, hi_n - opt.value_lo));
      st.reason =
          fmt("outside the data: the interval reaches the highest simulated %s (%g)", L, hi_n);
      extend = true;
    } else {
      // The simulated values either side of the best: the surrogate is
      // uncertain across that bracket, unless one of them is as close to the
      // best as the lab curve can tell apart.
      std::size_t k = 0;
      while (k + 2 < nodes.size() && best > nodes[k + 1].value) ++k;
      const double a = nodes[k].value, b = nodes[k + 1].value;
      const double limit = std::max(tol, opt.interval_fraction * 0.5 * (out.inv.hi - out.inv.lo));
      if (std::min(best - a, b - best) <= limit) {
        out.stop_reason =
            fmt("resolved: the simulated %s = %g is within %g Pa s of the best (the larger of %g "
                "of it and %g of the interval's half-width)",
                L, best - a <= b - best ? a : b, limit, opt.value_rel_tol, opt.interval_fraction);
        break;
      }
      st.value = best;
      st.reason = fmt("uncertain: the best %s lies between the simulated %g and %g", L, a, b);
    }
    {
      const std::vector<FitNode>& n = nodes;
      const auto model = [&](double ca, double e) { return surrogate_theta(n, ca, e, direction); };
      // Outside the nodes the surrogate has no prediction; the misfit at the
      // nearest node stands in for it.
      st.predicted_misfit = calibration::curve_misfit(
          lab, model, std::clamp(st.value, nodes.front().value, nodes.back().value));
    }
    std::string err;
    const auto node = simulate(st.value, err);
    if (!node) {
      st.simulated_misfit = std::nan("");
      st.best_after = out.inv.value;
      st.misfit_after = out.inv.misfit;
      out.steps.push_back(st);
      out.stop_reason = fmt("the simulation at %s = %g failed: ", L, st.value) + err;
      break;
    }
    FitNode nn = *node;
    nn.value = st.value;
    st.simulated_misfit = node_misfit(lab, nn, direction);
    auto at = std::find_if(nodes.begin(), nodes.end(), [&](const FitNode& x) {
      return std::abs(x.value - nn.value) <= 1e-12 * std::max(1.0, range);
    });
    if (at != nodes.end())
      *at = nn;
    else
      nodes.insert(
          std::upper_bound(nodes.begin(), nodes.end(), nn,
                           [](const FitNode& x, const FitNode& y) { return x.value < y.value; }),
          nn);
    out.inv = invert_surrogate(lab, nodes, direction);
    st.best_after = out.inv.value;
    st.misfit_after = out.inv.misfit;
    out.steps.push_back(st);
    const double dm = std::abs(st.simulated_misfit - st.predicted_misfit);
    const double moved = std::abs(st.best_after - st.value);
    const double tol_after = tol_at(st.best_after);
    if (!extend &&
        dm <= opt.misfit_rel_tol * std::max(st.predicted_misfit, st.simulated_misfit) +
                  1.0 / lab.size() &&
        moved <= std::max(tol_after, opt.interval_fraction * 0.5 * (out.inv.hi - out.inv.lo))) {
      out.stop_reason = fmt("confirmed: the simulated misfit %.4g agrees with the surrogate's %.4g",
                            st.simulated_misfit, st.predicted_misfit);
      break;
    }
  }
  double nearest = tol_at(out.inv.value);
  for (const auto& n : nodes)
    if (std::abs(n.value - out.inv.value) <= nearest) {
      nearest = std::abs(n.value - out.inv.value);
      out.node_at_best = n;
      out.node_at_best_misfit = node_misfit(lab, n, direction);
    }
  out.nodes = std::move(nodes);
  return out;
}

}  // namespace dca::studies
