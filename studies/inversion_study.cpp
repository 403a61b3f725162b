#include "studies/inversion_study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "calibration/inversion.hpp"
#include "calibration/lab_curve.hpp"
#include "core/forces/interfacial_viscosity.hpp"
#include "core/scene_io/scene_json.hpp"
#include "studies/multi_inversion.hpp"
#include "studies/tube_fits.hpp"

using nlohmann::json;

namespace dca::studies {
namespace {

json finite(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

}  // namespace

std::vector<calibration::LabPoint> lab_points(const InversionRequest& req) {
  auto lab = calibration::read_lab_curve(req.target, req.eta, req.gamma);
  std::vector<calibration::LabPoint> use;
  for (auto& p : lab) {
    if (req.direction == "both") {
      if (p.direction.empty())
        throw std::invalid_argument("--direction both: '" + req.target +
                                    "' needs a direction column (advancing | receding) on every "
                                    "row");
      use.push_back(p);
    } else if (p.direction.empty() || p.direction == req.direction) {
      p.direction = req.direction;
      use.push_back(p);
    }
  }
  if (use.empty())
    throw std::invalid_argument("--target: no " + req.direction + " rows in '" + req.target + "'");
  return use;
}

// The --verify spec with the levers set and the lab's direction in place of
// any eta*, slip-length, zeta, pinning or direction axis it varies, named after its role.
StudySpec sweep_spec(const std::string& verify,
                     const std::vector<std::pair<std::string, double>>& set,
                     const std::string& direction, const std::string& role) {
  json spec = core::read_json_file(verify);
  if (!spec.is_object() || !spec.contains("vary") || !spec["vary"].is_array())
    throw std::invalid_argument("--verify: '" + verify + "' is not a sweep spec with /vary");
  json vary = json::array();
  for (const auto& ax : spec["vary"]) {
    const std::string p = expand_param(ax.value("param", ""));
    const bool set_here =
        std::any_of(set.begin(), set.end(), [&](const auto& s) { return s.first == p; });
    if (p == "forces.interfacial_viscosity.eta_star" || p == "substrate.direction" ||
        p == "forces.interfacial_viscosity.slip_length" || set_here)
      continue;
    vary.push_back(ax);
  }
  for (const auto& [path, v] : set) vary.push_back({{"param", path}, {"values", {v}}});
  vary.push_back({{"param", "direction"}, {"values", {direction}}});
  spec["vary"] = vary;
  std::string name = spec.value("name", std::string("study")) + "_" + role + "_" + direction;
  for (const auto& kv : set) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "_%.6g", kv.second);
    name += buf;
  }
  spec["name"] = name;
  return parse_study_spec(spec, std::filesystem::path(verify).parent_path().string(),
                          "--verify '" + verify + "'");
}

std::optional<FitNode> fit_sweep(db::Store& store, const std::string& study, double theta_s,
                                 const FitNode& like, std::string& error) {
  TubeFitOptions fo;
  fo.study = study;
  fo.theta_s_advancing = fo.theta_s_receding = theta_s;
  fo.fit = like.options;
  const auto vf = fit_tube_runs(store, fo);
  if (vf.size() != 1 || !vf[0].error.empty()) {
    error = vf.empty() ? "no runs with an angle" : vf[0].error;
    return std::nullopt;
  }
  FitNode node;
  node.A = vf[0].fit.A;
  node.B = vf[0].fit.B;
  node.theta_s = vf[0].theta_s;
  node.ca_min = vf[0].fit.ca_min;
  node.normalised = like.normalised;
  node.fit_id = vf[0].fit_id;
  node.eta_star = vf[0].eta_star;
  node.zeta = vf[0].zeta;
  node.levers = vf[0].levers;
  node.levers["eta_star"] = node.eta_star;
  node.levers["zeta"] = node.zeta;
  node.ca_lo = vf[0].fit.ca_lo;
  node.ca_hi = vf[0].fit.ca_hi;
  node.options = fo.fit;
  node.study = study;
  if (!vf[0].run_ids.empty()) set_eq18_from_run(store, vf[0].run_ids.front(), node);
  return node;
}

namespace {

// The simulated sweeps of one inversion: each run through run_study and
// fitted with the stored fits' options; their records for the result.
class Sweeps {
 public:
  Sweeps(db::Store& store, const InversionRequest& req, const InvertParam& param,
         const std::vector<FitNode>& nodes, const InversionWatch& watch)
      : store_(store), req_(req), param_(param), nodes_(nodes), watch_(watch) {}

  // The node at value e, or nullopt with `error` set.
  std::optional<FitNode> at(double e, const std::string& role, std::string& error) {
    const StudySpec spec = sweep_spec(req_.verify, {{param_.path, e}}, req_.direction, role);
    if (watch_.note) {
      char line[256];
      std::snprintf(line, sizeof line, "%s: sweep at %s = %g Pa s (%s)", role.c_str(),
                    param_.label.c_str(), e, spec.name.c_str());
      watch_.note(line);
    }
    StudyOptions opt;
    opt.threads = req_.threads;
    const StudyOutcome out =
        run_study(spec, store_, opt, watch_.progress_for ? watch_.progress_for(spec) : nullptr);
    if (watch_.study_done) watch_.study_done(out);
    const StudyReport& rep = out.report;
    ran_ += static_cast<int>(rep.ran);
    json rec = {{"role", role},   {"study", spec.name},   {param_.name, e},
                {"ran", rep.ran}, {"reused", rep.reused}, {"failed", rep.failed}};
    std::optional<FitNode> node = fit(spec.name, e, error);
    if (node)
      rec.update({{"A", node->A}, {"B", node->B}, {"fit_id", node->fit_id}});
    else
      rec["error"] = error;
    records_.push_back(rec);
    return node;
  }
  const json& records() const { return records_; }
  int simulations() const { return ran_; }

 private:
  // theta_s of the surrogate at e (its rate-independent limit; the nearest
  // fitted value outside their range), and the stored fits' options.
  // Fitted with the stored fits' options and theta_s of the surrogate at e
  // (its rate-independent limit; the nearest fitted value outside their range).
  std::optional<FitNode> fit(const std::string& study, double e, std::string& error) {
    const double ec = std::clamp(e, nodes_.front().value, nodes_.back().value);
    auto node = fit_sweep(store_, study, surrogate_theta(nodes_, 1e-300, ec, req_.direction),
                          nodes_.front(), error);
    if (node) node->value = e;
    return node;
  }

  db::Store& store_;
  const InversionRequest& req_;
  const InvertParam& param_;
  const std::vector<FitNode>& nodes_;  // the stored fits, before refinement
  const InversionWatch& watch_;
  json records_ = json::array();
  int ran_ = 0;
};

double slip_at(const FitNode& n0, double e) {
  return core::InterfacialViscosity::slip_from_eta_star(n0.eta, n0.L0, e, n0.area_over_L0);
}

// Keys name the parameter ("eta_star" or "zeta"); an eta* inversion also
// gives the slip length through Eq. 18, a zeta one the other parameters the
// fitted runs shared.
json inversion_json(const InversionRequest& req, const InvertParam& P,
                    const std::vector<calibration::LabPoint>& use, const RefinedInversion& ref,
                    const RefineOptions& ro) {
  const auto& inv = ref.inv;
  const auto& n0 = ref.nodes.front();
  const bool eq18 = P.name == "eta_star";
  json j = {
      {"param", P.name},
      {P.name, inv.value},
      {"slip_length", eq18 ? finite(slip_at(n0, inv.value)) : json(nullptr)},
      {"interval",
       {{P.name, {inv.lo, inv.hi}},
        {"slip_length",
         eq18 ? json{finite(slip_at(n0, inv.hi)), finite(slip_at(n0, inv.lo))} : json(nullptr)}}},
      {"misfit", inv.misfit},
      {"misfit_units", use.front().sigma > 0 ? "chi^2 / n (lab sigmas)" : "deg^2 (mean)"},
      {"at_bound", inv.at_bound},
      {"direction", req.direction},
      {"points", use.size()},
      {"method", inv.method},
      {"evaluations", inv.evaluations},
      {"slip_from", eq18 ? json{{"eta", n0.eta}, {"L0", n0.L0}, {"equation", "Bao et al. Eq. 18"}}
                         : json(nullptr)},
      {"held", {{P.other, P.other_of(n0)}}}};
  json fits = json::array();
  for (const auto& n : ref.nodes)
    fits.push_back({{P.name, n.value},
                    {"A", n.A},
                    {"B", n.B},
                    {"theta_s", n.theta_s},
                    {"fit_id", n.fit_id},
                    {"study", n.study}});
  j["surrogate"] = {
      {"fits", fits},
      {P.name + "_range", {n0.value, ref.nodes.back().value}},
      {"interpolation", "ln A, B, theta_s: monotone cubic (Fritsch-Carlson) in " + P.label}};
  json steps = json::array();
  for (const auto& st : ref.steps)
    steps.push_back({{P.name, st.value},
                     {"reason", st.reason},
                     {"predicted_misfit", st.predicted_misfit},
                     {"simulated_misfit", finite(st.simulated_misfit)},
                     {"best_after", st.best_after},
                     {"misfit_after", st.misfit_after}});
  j["refinement"] = {{"max_simulations", req.refine},
                     {P.name + "_bounds", {ro.value_lo, ro.value_hi}},
                     {"steps", steps},
                     {"stop_reason", ref.stop_reason}};
  return j;
}

// The verification: a simulated sweep at the best value, its own fit's
// misfit beside the surrogate's. Refinement that ended on a simulated value
// has it already.
json verification(const std::vector<calibration::LabPoint>& use, const InversionRequest& req,
                  const InvertParam& P, const RefinedInversion& ref, Sweeps& sweeps) {
  if (ref.node_at_best)
    return {{"study", ref.node_at_best->study},
            {P.name, ref.node_at_best->value},
            {"misfit", ref.node_at_best_misfit},
            {"A", ref.node_at_best->A},
            {"B", ref.node_at_best->B},
            {"fit_id", ref.node_at_best->fit_id},
            {"ran", 0},
            {"from", "a simulated " + P.label + " at the best (no new run)"}};
  std::string err;
  const auto vn = sweeps.at(ref.inv.value, "verify", err);
  json ver = sweeps.records().back();
  ver["misfit"] = vn ? json(node_misfit(use, *vn, req.direction)) : json(nullptr);
  return ver;
}

// Stored in the fits table (kind "inversion") with what a report draws: the
// lab points, the surrogate's curve at the best value and the misfit profile
// over the fitted range; linked to the runs of the fits it used.
std::int64_t store_inversion(db::Store& store, const InversionRequest& req, const InvertParam& P,
                             const std::vector<calibration::LabPoint>& use,
                             const RefinedInversion& ref, const json& j) {
  json rec_j = j;
  rec_j["target"] = req.target;
  if (!req.study.empty()) rec_j["study"] = req.study;
  json labj = json::array();
  double ca_lo = use.front().ca, ca_hi = use.front().ca;
  for (const auto& p : use) {
    labj.push_back({{"ca", p.ca}, {"theta_d", p.theta_d}, {"sigma", p.sigma}});
    ca_lo = std::min(ca_lo, p.ca);
    ca_hi = std::max(ca_hi, p.ca);
  }
  rec_j["lab"] = labj;
  const auto final_model = [&](double ca, double e) {
    return surrogate_theta(ref.nodes, ca, e, req.direction);
  };
  json cca = json::array(), cth = json::array();
  for (int k = 0; k < 60; ++k) {
    const double ca = ca_hi > ca_lo ? ca_lo * std::pow(ca_hi / ca_lo, k / 59.0) : ca_lo;
    cca.push_back(ca);
    cth.push_back(finite(final_model(ca, ref.inv.value)));
  }
  rec_j["curve"] = {{"ca", cca}, {"theta_d", cth}};
  json pe = json::array(), pm = json::array();
  const double e0 = ref.nodes.front().value, e1 = ref.nodes.back().value;
  for (int k = 0; k < 81; ++k) {
    const double e = e0 + (e1 - e0) * k / 80.0;
    pe.push_back(e);
    pm.push_back(finite(calibration::curve_misfit(use, final_model, e)));
  }
  rec_j["profile"] = {{P.name, pe}, {"misfit", pm}};
  std::vector<std::int64_t> node_ids;
  for (const auto& n : ref.nodes) node_ids.push_back(n.fit_id);
  return store_inversion_record(store, req.study, rec_j, node_ids);
}
}  // namespace

std::int64_t store_inversion_record(db::Store& store, const std::string& study, const json& record,
                                    const std::vector<std::int64_t>& fit_ids) {
  db::ResultRecord rec;
  rec.kind = "inversion";
  if (!study.empty())
    if (const auto s = store.study(study)) rec.study_id = s->id;
  rec.result_json = record.dump();
  for (const auto& f : store.fits())
    if (std::find(fit_ids.begin(), fit_ids.end(), f.id) != fit_ids.end())
      rec.run_ids.insert(rec.run_ids.end(), f.run_ids.begin(), f.run_ids.end());
  std::sort(rec.run_ids.begin(), rec.run_ids.end());
  rec.run_ids.erase(std::unique(rec.run_ids.begin(), rec.run_ids.end()), rec.run_ids.end());
  return store.store_fit(rec);
}

json ca_coverage(const std::vector<calibration::LabPoint>& use, double fit_lo, double fit_hi) {
  double lab_lo = use.front().ca, lab_hi = use.front().ca;
  for (const auto& p : use) lab_lo = std::min(lab_lo, p.ca), lab_hi = std::max(lab_hi, p.ca);
  if (!(fit_hi > 0) || !std::isfinite(fit_hi))
    return {{"lab", {lab_lo, lab_hi}}, {"fits", nullptr}};
  if (lab_hi < fit_lo || lab_lo > fit_hi) {
    char msg[300];
    std::snprintf(msg, sizeof msg,
                  "--target: the lab curve's Ca range [%.3g, %.3g] lies outside the fitted runs' "
                  "[%.3g, %.3g]: sweep Ca over the lab's range first",
                  lab_lo, lab_hi, fit_lo, fit_hi);
    throw std::invalid_argument(msg);
  }
  return {{"lab", {lab_lo, lab_hi}},
          {"fits", {fit_lo, fit_hi}},
          {"extrapolated", lab_lo < fit_lo * (1 - 1e-9) || lab_hi > fit_hi * (1 + 1e-9)}};
}

void check_request(const InversionRequest& r, const std::string& db_path) {
  const std::vector<std::string> levers = r.params.empty() ? std::vector{r.param} : r.params;
  for (const auto& p : levers)
    if (p != "eta_star" && p != "slip_length" && p != "zeta" && p != "theta_r" && p != "theta_a")
      throw std::invalid_argument("--param: '" + p +
                                  "'; allowed eta_star, slip_length, zeta, theta_r, theta_a "
                                  "(several comma-separated)");
  if (r.direction != "advancing" && r.direction != "receding" && r.direction != "both")
    throw std::invalid_argument("--direction: '" + r.direction +
                                "'; allowed advancing, receding, both");
  if (r.refine > 0 && r.verify.empty())
    throw std::invalid_argument(
        "--refine: needs --verify SPEC, the sweep over Ca that each new value is simulated with");
  if (r.refine < 0 || r.refine > 20)
    throw std::invalid_argument("--refine: " + std::to_string(r.refine) +
                                "; allowed 0 .. 20 simulated values");
  if (!std::filesystem::exists(db_path))
    throw std::invalid_argument("--db: '" + db_path +
                                "' does not exist (run dca study and dca fit first)");
}

InversionOutcome invert_lab_curve(db::Store& store, const InversionRequest& req_in,
                                  const InversionWatch& watch) {
  const auto t0 = std::chrono::steady_clock::now();
  InversionRequest req = req_in;
  if (req.params.size() == 1) req.param = req.params.front();
  const std::optional<std::string> study =
      req.study.empty() ? std::nullopt : std::optional(req.study);
  // The slip length is a Navier wall's where the fits record one, else the
  // paper's, through eta* and Eq. 18.
  if (req.params.size() <= 1 && req.param == "slip_length" &&
      !fits_record_lever(store, "slip_length", study))
    req.param = "eta_star";
  if (req.params.size() > 1 || req.direction == "both" ||
      (req.param != "eta_star" && req.param != "zeta")) {
    if (req.params.empty()) req.params = {req.param};
    return invert_lab_curve_grid(store, req, watch);
  }
  const auto use = lab_points(req);
  const InvertParam P = invert_param(req.param);
  const auto nodes = surrogate_nodes(store, req.direction, study, P);
  if (nodes.size() < 2)
    throw std::invalid_argument("the store holds " + std::to_string(nodes.size()) + " " +
                                req.direction + " power-law fit(s) at distinct " + P.label +
                                "; the surrogate needs 2: run a sweep over " + P.label +
                                " and dca fit first");
  const double value_hi = req.value_max ? *req.value_max : 2 * nodes.back().value;
  if (!(value_hi >= nodes.back().value) || !std::isfinite(value_hi))
    throw std::invalid_argument("--max: must be >= the largest fitted " + P.label + " (" +
                                std::to_string(nodes.back().value) + " Pa s) and finite");
  double fit_lo = 0, fit_hi = std::numeric_limits<double>::infinity();
  for (const auto& n : nodes)
    fit_lo = std::max(fit_lo, n.ca_lo), fit_hi = std::min(fit_hi, n.ca_hi);
  const json coverage = ca_coverage(use, fit_lo, fit_hi);

  Sweeps sweeps(store, req, P, nodes, watch);
  RefineOptions ro;
  ro.label = P.label;
  ro.max_simulations = req.refine;
  ro.value_lo = 0;
  ro.value_hi = value_hi;
  InversionOutcome out;
  out.refined = refine_inversion(
      use, nodes, req.direction,
      [&](double e, std::string& err) { return sweeps.at(e, "refine", err); }, ro);
  const RefinedInversion& ref = out.refined;
  out.lab_points = use.size();
  out.slip_length = P.name == "eta_star" ? slip_at(ref.nodes.front(), ref.inv.value) : std::nan("");
  json& j = out.result;
  j = inversion_json(req, P, use, ref, ro);
  if (!req.verify.empty()) j["verification"] = verification(use, req, P, ref, sweeps);
  j["ca_coverage"] = coverage;
  j["sweeps"] = sweeps.records();
  j["simulations"] = sweeps.simulations();
  j["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  j["fit_id"] = store_inversion(store, req, P, use, ref, j);
  return out;
}

}  // namespace dca::studies
