#include "studies/tube_fits.hpp"

#include <cmath>

#include <map>
#include <stdexcept>
#include <string>
#include <tuple>
#include "core/physics_version.hpp"
#include "core/run_result.hpp"

using nlohmann::json;

namespace dca::studies {
namespace {

struct Row {
  std::int64_t id;
  double ca, theta_d, theta_std;
};
struct Group {
  std::vector<Row> rows;
  std::vector<std::pair<std::int64_t, std::string>> failed;
  std::vector<std::int64_t> unmeasured;
};

double num(const json& j, const char* k) {
  return j.contains(k) && j[k].is_number() ? j[k].get<double>() : std::nan("");
}

}  // namespace

std::map<std::string, double> fit_levers(const json& scene) {
  const json forces = scene.is_object() ? scene.value("forces", json::object()) : json::object();
  auto at = [&](const char* force, const char* key) {
    return forces.contains(force) && forces[force].is_object() ? num(forces[force], key)
                                                               : std::nan("");
  };
  auto or0 = [](double v) { return std::isfinite(v) ? v : 0.0; };
  std::map<std::string, double> l{{"eta_star", or0(at("interfacial_viscosity", "eta_star"))},
                                  {"zeta", or0(at("contact_line_friction", "zeta"))}};
  if (forces.contains("laminar_viscosity") && forces["laminar_viscosity"].is_object() &&
      forces["laminar_viscosity"].value("wall", "") == "navier")
    l["slip_length"] = or0(at("laminar_viscosity", "slip_length"));
  if (forces.contains("contact_line_pinning") && forces["contact_line_pinning"].is_object()) {
    const double r = at("contact_line_pinning", "theta_r"),
                 a = at("contact_line_pinning", "theta_a");
    if (std::isfinite(r)) l["theta_r"] = r;
    if (std::isfinite(a)) l["theta_a"] = a;
  }
  return l;
}

json to_json(const TubeFit& f) {
  json j = {{"eta_star", f.eta_star},
            {"zeta", f.zeta},
            {"direction", f.direction},
            {"theta_s", f.theta_s},
            {"theta_s_source", f.theta_s_source},
            {"run_ids", f.run_ids},
            {"fit_id", f.fit_id}};
  for (const auto& [k, v] : f.levers) j[k] = v;
  json failed = json::array();
  for (const auto& [id, why] : f.skipped_failed)
    failed.push_back({{"run_id", id}, {"termination", why}});
  j["skipped_failed"] = failed;
  j["skipped_unmeasured"] = f.skipped_unmeasured;
  if (!f.error.empty()) {
    j["error"] = f.error;
    return j;
  }
  const auto& p = f.fit;
  j.update({{"A", p.A},
            {"B", p.B},
            {"A_stderr", p.A_stderr},
            {"B_stderr", p.B_stderr},
            {"cov_AB", p.cov_AB},
            {"cor", p.cor},
            {"rms", p.rms},
            {"n", p.n},
            {"left_out", p.left_out},
            {"ca_lo", p.ca_lo},
            {"ca_hi", p.ca_hi},
            {"ca_min", p.ca_min},
            {"form", p.form},
            {"sigma_floor", p.sigma_floor},
            {"space", p.space},
            {"termination", p.termination},
            {"paper_B", f.paper_B ? json(*f.paper_B) : json(nullptr)}});
  return j;
}

std::vector<TubeFit> fit_tube_runs(db::Store& store, const TubeFitOptions& opt) {
  std::optional<std::int64_t> study_id;
  if (opt.study) {
    const auto s = store.study(*opt.study);
    if (!s)
      throw std::invalid_argument("--study: no study named '" + *opt.study + "' in the store");
    study_id = s->id;
  }
  // (eta*, zeta, the other levers, direction) -> rows with an angle, and the runs left out
  std::map<std::tuple<double, double, std::map<std::string, double>, std::string>, Group> groups;
  for (const auto& r : store.runs(study_id)) {
    const json scene = json::parse(r.scene_json, nullptr, false);
    const json sum = json::parse(r.summary_json, nullptr, false);
    if (!scene.is_object() || !sum.is_object() || !scene.contains("probes") ||
        !scene["probes"].contains("tube") || !scene.contains("substrate"))
      continue;
    // The levers from the scene, so that a failed run (no summary values) is
    // placed in its group too.
    auto levers = fit_levers(scene);
    const double eta = levers.at("eta_star"), zeta = levers.at("zeta");
    levers.erase("eta_star");
    levers.erase("zeta");
    // Runs of another physics version are another model: fitted apart from
    // this engine's, never with them.
    if (r.physics_version != core::kPhysicsVersion) levers["physics_version"] = r.physics_version;
    if (opt.eta_star && std::abs(eta - *opt.eta_star) > 1e-12 * std::max(1.0, *opt.eta_star))
      continue;
    const std::string dir = scene["substrate"].value("direction", "advancing");
    Group& g = groups[{eta, zeta, levers, dir}];
    if (core::is_failure_name(r.termination)) {
      g.failed.emplace_back(r.id, r.termination);
      continue;
    }
    const double th = num(sum, "theta_d"), ca = num(sum, "ca");
    if (!std::isfinite(th) || !(ca > 0)) {
      g.unmeasured.push_back(r.id);
      continue;
    }
    const double se = num(sum, "theta_d_stderr");
    g.rows.push_back({r.id, ca, th, std::isfinite(se) ? se : 0.0});
  }
  std::size_t measured = 0;
  for (const auto& [k, g] : groups) measured += g.rows.size();
  if (measured == 0)
    throw std::invalid_argument("no capillary-tube runs with a theta_d and Ca > 0" +
                                std::string(opt.study ? " in study '" + *opt.study + "'" : "") +
                                (opt.eta_star ? " at that eta*" : ""));
  std::vector<TubeFit> out;
  for (auto& [key, group] : groups) {
    const auto& rows = group.rows;
    TubeFit f;
    f.eta_star = std::get<0>(key);
    f.zeta = std::get<1>(key);
    f.levers = std::get<2>(key);
    f.direction = std::get<3>(key);
    f.skipped_failed = group.failed;
    f.skipped_unmeasured = group.unmeasured;
    if (rows.empty()) {
      f.error = "no run of this group has a theta_d";
      out.push_back(std::move(f));
      continue;
    }
    const auto& given = f.direction == "advancing" ? opt.theta_s_advancing : opt.theta_s_receding;
    if (given) {
      f.theta_s = *given;
      f.theta_s_source = "given";
    } else {
      const auto slow = std::min_element(rows.begin(), rows.end(),
                                         [](const Row& a, const Row& b) { return a.ca < b.ca; });
      f.theta_s = slow->theta_d;
      char buf[64];
      std::snprintf(buf, sizeof buf, "slowest run (Ca = %.3g)", slow->ca);
      f.theta_s_source = buf;
    }
    if (std::abs(f.eta_star - 0.003) < 1e-9 && f.zeta == 0)
      f.paper_B = f.direction == "advancing" ? 0.531 : 0.406;
    std::vector<calibration::AnglePoint> pts;
    for (const auto& r : rows) {
      pts.push_back({r.ca, r.theta_d, r.theta_std});
      f.run_ids.push_back(r.id);
    }
    calibration::PowerLawOptions po = opt.fit;
    po.theta_s = f.theta_s;
    try {
      f.fit = calibration::fit_power_law(pts, po);
      db::ResultRecord rec;
      rec.study_id = study_id;
      rec.kind = "power_law";
      json j = to_json(f);
      j["huber"] = po.huber > 0 ? json(po.huber) : json(nullptr);
      if (opt.study) j["study"] = *opt.study;
      rec.result_json = j.dump();
      rec.run_ids = f.run_ids;
      f.fit_id = store.store_fit(rec);
    } catch (const std::invalid_argument& e) {
      f.error = e.what();
    }
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace dca::studies
