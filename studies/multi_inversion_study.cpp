// dca invert over several levers, or both directions: the grid surrogate
// (studies/multi_inversion.hpp), its inversion, a --verify sweep at the best
// point in each of the lab's directions, and the record a report draws,
// stored in the fits table (kind "inversion").
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "calibration/inversion.hpp"
#include "studies/inversion_study.hpp"
#include "studies/multi_inversion.hpp"

using nlohmann::json;

namespace dca::studies {
namespace {

json finite(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

std::vector<calibration::LabPoint> of_direction(const std::vector<calibration::LabPoint>& lab,
                                                const std::string& dir) {
  std::vector<calibration::LabPoint> out;
  for (const auto& p : lab)
    if (p.direction == dir) out.push_back(p);
  return out;
}

// A sweep at the best point in one direction, fitted: its record and the
// misfit of that direction's lab points against it.
json verify_direction(db::Store& store, const InversionRequest& req, const GridSurrogate& g,
                      const std::vector<double>& best, const std::string& dir,
                      const std::vector<calibration::LabPoint>& pts, const InversionWatch& watch,
                      int& ran) {
  std::vector<std::pair<std::string, double>> set;
  for (std::size_t k = 0; k < g.params.size(); ++k) set.emplace_back(g.params[k].path, best[k]);
  const StudySpec spec = sweep_spec(req.verify, set, dir, "verify");
  if (watch.note) watch.note("verify: sweep at the best point, " + dir + " (" + spec.name + ")");
  StudyOptions opt;
  opt.threads = req.threads;
  const StudyOutcome out =
      run_study(spec, store, opt, watch.progress_for ? watch.progress_for(spec) : nullptr);
  if (watch.study_done) watch.study_done(out);
  ran += static_cast<int>(out.report.ran);
  json rec = {{"study", spec.name},
              {"direction", dir},
              {"ran", out.report.ran},
              {"reused", out.report.reused},
              {"failed", out.report.failed}};
  std::string err;
  const auto node =
      fit_sweep(store, spec.name, g.theta(dir, 1e-300, best), g.nodes.at(dir).front(), err);
  if (!node) {
    rec["error"] = err;
    rec["misfit"] = nullptr;
    return rec;
  }
  rec.update({{"A", node->A},
              {"B", node->B},
              {"theta_s", node->theta_s},
              {"fit_id", node->fit_id},
              {"misfit", node_misfit(pts, *node, dir)}});
  return rec;
}

json surrogate_json(const GridSurrogate& g) {
  json fits = json::array();
  for (const auto& [dir, nodes] : g.nodes)
    for (const auto& n : nodes) {
      json f = {{"direction", dir},     {"A", n.A},           {"B", n.B},
                {"theta_s", n.theta_s}, {"fit_id", n.fit_id}, {"study", n.study}};
      for (const auto& p : g.params) f[p.name] = n.levers.at(p.name);
      fits.push_back(f);
    }
  json axes = json::object();
  for (std::size_t k = 0; k < g.params.size(); ++k) axes[g.params[k].name] = g.axes[k];
  return {{"fits", fits},
          {"axes", axes},
          {"interpolation",
           "ln A, B, theta_s: monotone cubic (Fritsch-Carlson) along each lever in turn over the "
           "tensor grid of fits"}};
}

// The surrogate's curve at the best point over each direction's lab Ca range,
// and each lever's profile misfit across its axis.
void curves_and_profiles(json& j, const std::vector<calibration::LabPoint>& use,
                         const GridSurrogate& g, const calibration::MultiInversionResult& inv) {
  json curves = json::object();
  for (const auto& [dir, nodes] : g.nodes) {
    const auto pts = of_direction(use, dir);
    double lo = pts.front().ca, hi = pts.front().ca;
    for (const auto& p : pts) lo = std::min(lo, p.ca), hi = std::max(hi, p.ca);
    json cca = json::array(), cth = json::array();
    for (int k = 0; k < 60; ++k) {
      const double ca = hi > lo ? lo * std::pow(hi / lo, k / 59.0) : lo;
      cca.push_back(ca);
      cth.push_back(finite(g.theta(dir, ca, inv.value)));
    }
    curves[dir] = {{"ca", cca}, {"theta_d", cth}};
  }
  j["curves"] = curves;
  std::vector<double> lo, hi;
  for (const auto& a : g.axes) lo.push_back(a.front()), hi.push_back(a.back());
  const auto model = [&](const calibration::LabPoint& p, const std::vector<double>& x) {
    return g.theta(p.direction, p.ca, x);
  };
  json profiles = json::object();
  for (std::size_t k = 0; k < g.params.size(); ++k) {
    json px = json::array(), pm = json::array();
    for (int i = 0; i < 41; ++i) {
      const double v = lo[k] + (hi[k] - lo[k]) * i / 40.0;
      std::vector<double> x = inv.value;
      x[k] = v;
      px.push_back(v);
      pm.push_back(finite(calibration::profile_misfit(use, model, lo, hi, x, k)));
    }
    profiles[g.params[k].name] = {{"x", px}, {"misfit", pm}};
  }
  j["profiles"] = profiles;
}

std::int64_t store_grid_inversion(db::Store& store, const InversionRequest& req,
                                  const std::vector<calibration::LabPoint>& use,
                                  const GridSurrogate& g, const json& j) {
  json rec_j = j;
  rec_j["target"] = req.target;
  if (!req.study.empty()) rec_j["study"] = req.study;
  json labj = json::array();
  for (const auto& p : use)
    labj.push_back(
        {{"ca", p.ca}, {"theta_d", p.theta_d}, {"sigma", p.sigma}, {"direction", p.direction}});
  rec_j["lab"] = labj;
  std::vector<std::int64_t> ids;
  for (const auto& [dir, nodes] : g.nodes)
    for (const auto& n : nodes) ids.push_back(n.fit_id);
  return store_inversion_record(store, req.study, rec_j, ids);
}

}  // namespace

InversionOutcome invert_lab_curve_grid(db::Store& store, const InversionRequest& req,
                                       const InversionWatch& watch) {
  const auto t0 = std::chrono::steady_clock::now();
  if (req.refine > 0)
    throw std::invalid_argument(
        "--refine: refinement covers one lever (eta_star or zeta) in one direction; with several "
        "levers, a slip length or pinning angle, or both directions, --verify checks the best "
        "point");
  const auto use = lab_points(req);
  std::vector<std::string> dirs;
  for (const char* d : {"advancing", "receding"})
    if (std::any_of(use.begin(), use.end(), [&](const auto& p) { return p.direction == d; }))
      dirs.push_back(d);
  const std::optional<std::string> study =
      req.study.empty() ? std::nullopt : std::optional(req.study);
  const GridSurrogate g = grid_surrogate(store, req.params, dirs, study);
  json coverage = json::object();
  for (const auto& d : dirs) {
    const auto [lo, hi] = g.ca_range(d);
    coverage[d] = ca_coverage(of_direction(use, d), lo, hi);
  }
  const auto inv = invert_grid(use, g);

  InversionOutcome out;
  out.grid = true;
  out.lab_points = use.size();
  out.slip_length = std::nan("");
  json& j = out.result;
  std::string name;
  json values = json::object(), interval = json::object(), at_bound = json::object();
  bool any_bound = false;
  for (std::size_t k = 0; k < g.params.size(); ++k) {
    const auto& p = g.params[k];
    name += (k ? "+" : "") + p.name;
    values[p.name] = inv.value[k];
    interval[p.name] = {inv.lo[k], inv.hi[k]};
    at_bound[p.name] = static_cast<bool>(inv.at_bound[k]);
    any_bound = any_bound || inv.at_bound[k];
  }
  json params = json::array(), units = json::object();
  for (const auto& p : g.params) params.push_back(p.name), units[p.name] = p.unit;
  j = {{"param", name},
       {"params", params},
       {"units", units},
       {"values", values},
       {"interval", interval},
       {"at_bound", any_bound},
       {"at_bound_params", at_bound},
       {"misfit", inv.misfit},
       {"misfit_units", use.front().sigma > 0 ? "chi^2 / n (lab sigmas)" : "deg^2 (mean)"},
       {"direction", req.direction},
       {"directions", dirs},
       {"points", use.size()},
       {"method", inv.method},
       {"evaluations", inv.evaluations},
       {"held", g.held},
       {"surrogate", surrogate_json(g)},
       {"ca_coverage", coverage}};
  for (std::size_t k = 0; k < g.params.size(); ++k) j[g.params[k].name] = inv.value[k];
  curves_and_profiles(j, use, g, inv);
  int ran = 0;
  if (!req.verify.empty()) {
    json per = json::array();
    double sum = 0;
    bool all = true;
    for (const auto& d : dirs) {
      const auto pts = of_direction(use, d);
      per.push_back(verify_direction(store, req, g, inv.value, d, pts, watch, ran));
      if (per.back()["misfit"].is_number())
        sum += per.back()["misfit"].get<double>() * static_cast<double>(pts.size());
      else
        all = false;
    }
    j["verification"] = {{"sweeps", per},
                         {"misfit", all ? json(sum / use.size()) : json(nullptr)},
                         {"values", values}};
  }
  j["simulations"] = ran;
  j["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  j["fit_id"] = store_grid_inversion(store, req, use, g, j);
  return out;
}

}  // namespace dca::studies
