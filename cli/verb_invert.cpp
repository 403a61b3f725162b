// dca invert: the eta* (or slip length), or the contact-line friction zeta,
// whose predicted theta_d(Ca) best matches a lab curve (studies/inversion_study.hpp: the surrogate
// of the store's power-law fits, refinement and verification sweeps run as studies).
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli/study_display.hpp"
#include "cli/verbs.hpp"
#include "db/store.hpp"
#include "studies/inversion_study.hpp"

using nlohmann::json;

namespace dca::cli {
namespace {

struct InvertArgs {
  studies::InversionRequest req;
  std::string db, param = "eta_star";
};

// --param: one lever or several, comma-separated.
std::vector<std::string> split_params(const std::string& s) {
  std::vector<std::string> out;
  std::size_t at = 0;
  while (at <= s.size()) {
    const std::size_t end = std::min(s.find(',', at), s.size());
    out.push_back(s.substr(at, end - at));
    at = end + 1;
  }
  return out;
}

// Each sweep's line, progress and parallelism on stderr, as dca study shows them.
studies::InversionWatch sweep_display(const InvertArgs& a, const Common& c) {
  studies::InversionWatch w;
  if (c.quiet) return w;
  w.note = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
  w.progress_for = [db = a.db](const studies::StudySpec& s) {
    return study_progress(s.name, true, db);
  };
  w.study_done = [](const studies::StudyOutcome& o) { study_finished(o, true); };
  return w;
}

void print_inversion(const InvertArgs& a, const studies::InversionOutcome& o) {
  const json& j = o.result;
  const auto& ref = o.refined;
  const auto& inv = ref.inv;
  const auto& n0 = ref.nodes.front();
  const auto P = studies::invert_param(j["param"].get<std::string>());
  const char* L = P.label.c_str();
  std::printf("inversion of %s (%zu %s points) against %zu fits, %s in [%g, %g] Pa s\n",
              a.req.target.c_str(), o.lab_points, a.req.direction.c_str(), ref.nodes.size(), L,
              n0.value, ref.nodes.back().value);
  for (const auto& st : ref.steps)
    std::printf("refined at %s = %.5g (%s): misfit %.4g simulated, %.4g predicted\n", L, st.value,
                st.reason.c_str(), st.simulated_misfit, st.predicted_misfit);
  if (a.req.refine > 0) std::printf("refinement stopped: %s\n", ref.stop_reason.c_str());
  std::printf("%-11s = %.5g Pa s   interval [%.4g, %.4g]%s\n", L, inv.value, inv.lo, inv.hi,
              inv.at_bound ? "   (at a bound of the stored values: widen the sweep)" : "");
  if (P.name == "eta_star")
    std::printf("slip length = %.4g m (Eq. 18 with eta = %g Pa s, L0 = %g m)\n", o.slip_length,
                n0.eta, n0.L0);
  else
    std::printf("with eta*   = %g Pa s, eta = %g Pa s, L0 = %g m (the fitted runs')\n", n0.eta_star,
                n0.eta, n0.L0);
  std::printf("misfit      = %.4g %s (surrogate)\n", inv.misfit,
              j["misfit_units"].get<std::string>().c_str());
  if (const auto& c = j["ca_coverage"]; c.value("extrapolated", false))
    std::printf(
        "note: the lab's Ca [%.3g, %.3g] reaches beyond the fitted runs' [%.3g, %.3g]: the "
        "power laws are extrapolated there\n",
        c["lab"][0].get<double>(), c["lab"][1].get<double>(), c["fits"][0].get<double>(),
        c["fits"][1].get<double>());
  if (j.contains("verification")) {
    const json& v = j["verification"];
    if (v["misfit"].is_number())
      std::printf("verification: %s, %d run(s) ran, misfit %.4g (surrogate %.4g)\n",
                  v["study"].get<std::string>().c_str(), v["ran"].get<int>(),
                  v["misfit"].get<double>(), inv.misfit);
    else
      std::printf("verification: %s: %s\n", v["study"].get<std::string>().c_str(),
                  v["error"].get<std::string>().c_str());
  }
  std::printf("%d model evaluations (%s), %d simulation(s), %.1f s\n", inv.evaluations,
              inv.method.c_str(), j["simulations"].get<int>(), j["wall_s"].get<double>());
}

// Several levers, or both directions: what the grid procedure stored.
void print_grid_inversion(const InvertArgs& a, const studies::InversionOutcome& o) {
  const json& j = o.result;
  std::string dirs;
  for (const auto& d : j["directions"])
    dirs += (dirs.empty() ? "" : " and ") + d.get<std::string>();
  std::printf("inversion of %s (%zu %s points) against %zu fits on a grid over %s\n",
              a.req.target.c_str(), o.lab_points, dirs.c_str(), j["surrogate"]["fits"].size(),
              j["param"].get<std::string>().c_str());
  for (const auto& p : j["params"]) {
    const std::string n = p.get<std::string>();
    const auto& ax = j["surrogate"]["axes"][n];
    std::printf("%-11s = %.5g %s   interval [%.4g, %.4g]   (fitted %g .. %g)%s\n", n.c_str(),
                j["values"][n].get<double>(), j["units"][n].get<std::string>().c_str(),
                j["interval"][n][0].get<double>(), j["interval"][n][1].get<double>(),
                ax.front().get<double>(), ax.back().get<double>(),
                j["at_bound_params"][n].get<bool>() ? "   (at a bound of the fitted values: widen "
                                                      "the sweep)"
                                                    : "");
  }
  std::string held;
  for (const auto& [k, v] : j["held"].items()) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%s%s = %g", held.empty() ? "" : ", ", k.c_str(),
                  v.get<double>());
    held += buf;
  }
  if (!held.empty()) std::printf("held        : %s (the fits')\n", held.c_str());
  std::printf("misfit      = %.4g %s (surrogate)\n", j["misfit"].get<double>(),
              j["misfit_units"].get<std::string>().c_str());
  for (const auto& [d, c] : j["ca_coverage"].items())
    if (c.value("extrapolated", false))
      std::printf(
          "note: the %s lab Ca [%.3g, %.3g] reaches beyond the fitted runs' [%.3g, %.3g]: "
          "the power laws are extrapolated there\n",
          d.c_str(), c["lab"][0].get<double>(), c["lab"][1].get<double>(),
          c["fits"][0].get<double>(), c["fits"][1].get<double>());
  if (j.contains("verification")) {
    for (const auto& v : j["verification"]["sweeps"])
      if (v["misfit"].is_number())
        std::printf("verification: %s, %d run(s) ran, misfit %.4g (%s points)\n",
                    v["study"].get<std::string>().c_str(), v["ran"].get<int>(),
                    v["misfit"].get<double>(), v["direction"].get<std::string>().c_str());
      else
        std::printf("verification: %s: %s\n", v["study"].get<std::string>().c_str(),
                    v["error"].get<std::string>().c_str());
    if (j["verification"]["misfit"].is_number())
      std::printf("verification misfit, all points: %.4g (surrogate %.4g)\n",
                  j["verification"]["misfit"].get<double>(), j["misfit"].get<double>());
  }
  std::printf("%d model evaluations (%s), %d simulation(s), %.1f s\n", j["evaluations"].get<int>(),
              j["method"].get<std::string>().c_str(), j["simulations"].get<int>(),
              j["wall_s"].get<double>());
}

int cmd_invert(InvertArgs a, const Common& c) {
  a.req.threads = static_cast<int>(c.threads);
  a.req.params = split_params(a.param);
  a.req.param = a.req.params.front();
  studies::check_request(a.req, a.db);
  db::Store store(a.db);
  const auto out = studies::invert_lab_curve(store, a.req, sweep_display(a, c));
  if (c.json_out)
    std::cout << out.result.dump(2) << "\n";
  else if (out.grid)
    print_grid_inversion(a, out);
  else
    print_inversion(a, out);
  return 0;
}

}  // namespace

Verb add_invert(CLI::App& app, Common& c) {
  auto a = std::make_shared<InvertArgs>();
  auto& r = a->req;
  auto* inv = app.add_subcommand(
      "invert",
      "find the eta* (or slip length), the contact-line friction zeta, or several levers at once, "
      "whose theta_d(Ca) best matches a lab curve (advancing, receding or both)");
  inv->add_option("--target", r.target, "lab CSV: ca (or speed), theta_d, [direction], [sigma]")
      ->required();
  inv->add_option("--db", a->db, "SQLite store holding power-law fits (dca fit)")->required();
  inv->add_option("--study", r.study, "use only the fits of this study");
  inv->add_option("--param", a->param,
                  "the lever(s), comma-separated: eta_star, zeta (Pa s, "
                  "forces.contact_line_friction), slip_length (a Navier wall's where the fits "
                  "record one, else the paper's through eta* and Eq. 18), theta_r, theta_a "
                  "(forces.contact_line_pinning, deg)")
      ->capture_default_str();
  inv->add_option("--direction", r.direction,
                  "advancing, receding, or both (the lab file's direction column, fitted together)")
      ->capture_default_str();
  inv->add_option("--eta", r.eta, "viscosity for a speed column, Pa s");
  inv->add_option("--gamma", r.gamma, "surface tension for a speed column, N/m");
  inv->add_option("--verify", r.verify,
                  "sweep spec over Ca: rerun at the best value (through the study manager) and "
                  "compare; also the sweep that --refine simulates");
  inv->add_option("--refine", r.refine,
                  "simulate up to N new values where the surrogate is uncertain or outside its "
                  "data (0 .. 20; needs --verify)")
      ->capture_default_str();
  inv->add_option(
      "--max,--eta-star-max", r.value_max,
      "largest value refinement may simulate, Pa s (default: twice the largest fitted)");
  add_common(inv, c);
  return {inv, [a, &c] { return cmd_invert(*a, c); }};
}

}  // namespace dca::cli
