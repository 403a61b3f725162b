#include "studies/eta_star_inversion.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>

using nlohmann::json;

namespace dca::studies {

std::vector<FitNode> surrogate_nodes(db::Store& store, const std::string& direction,
                                     const std::optional<std::string>& study) {
  std::map<double, FitNode> latest;  // fits() is in id order: later ones replace
  for (const auto& rec : store.fits()) {
    if (rec.kind != "power_law") continue;
    const json j = json::parse(rec.result_json, nullptr, false);
    if (!j.is_object() || j.value("direction", "") != direction || !j.contains("A") ||
        !j["A"].is_number())
      continue;
    if (study && j.value("study", "") != *study) continue;
    FitNode n;
    n.eta_star = j["eta_star"].get<double>();
    n.A = j["A"].get<double>();
    n.B = j["B"].get<double>();
    n.theta_s = j["theta_s"].get<double>();
    n.ca_min = j.value("ca_min", 0.0);
    n.normalised = j.value("form", "plain") == "normalised";
    n.fit_id = rec.id;
    // eta, L0 and the contact area of the fitted runs, for Eq. 18.
    if (const auto r = rec.run_ids.empty() ? std::nullopt : store.run(rec.run_ids.front())) {
      const json s = json::parse(r->scene_json, nullptr, false);
      n.eta = s["material"]["eta"].get<double>();
      n.L0 = s["resolution"]["L0"].get<double>();
      if (s["forces"].contains("interfacial_viscosity"))
        n.area_over_L0 = s["forces"]["interfacial_viscosity"].value("area_over_L0", 1.0);
    }
    latest[n.eta_star] = n;
  }
  std::vector<FitNode> out;
  for (const auto& [e, n] : latest) out.push_back(n);
  return out;
}

double surrogate_theta(const std::vector<FitNode>& nodes, double ca, double eta_star,
                       const std::string& direction) {
  if (nodes.empty() || eta_star < nodes.front().eta_star - 1e-15 ||
      eta_star > nodes.back().eta_star + 1e-15)
    return std::nan("");
  std::size_t k = 0;
  while (k + 2 < nodes.size() && eta_star > nodes[k + 1].eta_star) ++k;
  const FitNode& a = nodes[k];
  const FitNode& b = nodes.size() > 1 ? nodes[k + 1] : nodes[k];
  const double f =
      b.eta_star > a.eta_star ? (eta_star - a.eta_star) / (b.eta_star - a.eta_star) : 0;
  const double lnA = (1 - f) * std::log(a.A) + f * std::log(b.A);
  const double B = (1 - f) * a.B + f * b.B;
  const double ts = (1 - f) * a.theta_s + f * b.theta_s;
  const double ca_min = (1 - f) * a.ca_min + f * b.ca_min;
  constexpr double kDeg = std::numbers::pi / 180.0;
  if (ca < ca_min) return ts;
  const double cs = std::cos(ts * kDeg);
  double y = std::exp(lnA) * std::pow(ca, B);
  if (a.normalised) y *= 1 + cs;
  const double c = direction == "receding" ? cs + y : cs - y;
  return c >= -1 && c <= 1 ? std::acos(c) / kDeg : std::nan("");
}

}  // namespace dca::studies
