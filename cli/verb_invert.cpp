// dca invert: the eta* (or slip length), or the contact-line friction zeta,
// whose predicted theta_d(Ca) best matches a lab curve (studies/inversion_study.hpp: the surrogate
// of the store's power-law fits, refinement and verification sweeps run as studies).
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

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

void check_flags(const InvertArgs& a) {
  const auto& r = a.req;
  if (a.param != "eta_star" && a.param != "slip_length" && a.param != "zeta")
    throw std::invalid_argument("--param: '" + a.param + "'; allowed eta_star, slip_length, zeta");
  if (r.direction != "advancing" && r.direction != "receding")
    throw std::invalid_argument("--direction: '" + r.direction + "'; allowed advancing, receding");
  if (r.refine > 0 && r.verify.empty())
    throw std::invalid_argument(
        "--refine: needs --verify SPEC, the sweep over Ca that each new value is simulated with");
  if (r.refine < 0 || r.refine > 20)
    throw std::invalid_argument("--refine: " + std::to_string(r.refine) +
                                "; allowed 0 .. 20 simulated values");
  if (!std::filesystem::exists(a.db))
    throw std::invalid_argument("--db: '" + a.db +
                                "' does not exist (run dca study and dca fit first)");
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
  const auto P = studies::invert_param(a.req.param);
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

int cmd_invert(InvertArgs a, const Common& c) {
  check_flags(a);
  a.req.threads = static_cast<int>(c.threads);
  a.req.param = a.param == "zeta" ? "zeta" : "eta_star";  // slip_length: eta* through Eq. 18
  db::Store store(a.db);
  const auto out = studies::invert_lab_curve(store, a.req, sweep_display(a, c));
  if (c.json_out)
    std::cout << out.result.dump(2) << "\n";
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
      "find the eta* (or slip length), or the contact-line friction zeta, whose theta_d(Ca) best "
      "matches a lab curve");
  inv->add_option("--target", r.target, "lab CSV: ca (or speed), theta_d, [direction], [sigma]")
      ->required();
  inv->add_option("--db", a->db, "SQLite store holding power-law fits (dca fit)")->required();
  inv->add_option("--study", r.study, "use only the fits of this study");
  inv->add_option("--param", a->param,
                  "eta_star, slip_length (eta* reported through Eq. 18) or zeta (Pa s, "
                  "forces.contact_line_friction)")
      ->capture_default_str();
  inv->add_option("--direction", r.direction, "advancing or receding")->capture_default_str();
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
