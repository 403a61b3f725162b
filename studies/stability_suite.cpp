#include "studies/stability_suite.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/errors.hpp"
#include "core/scene_io/scene_json.hpp"
#include "core/simulation.hpp"

using nlohmann::json;

namespace dca::studies {

const char* to_string(Expect e) {
  switch (e) {
    case Expect::finite:
      return "finite";
    case Expect::diagnosed:
      return "diagnosed";
    case Expect::finite_or_diagnosed:
      return "finite or diagnosed";
    case Expect::warned:
      return "warned";
    case Expect::refused:
      return "refused";
  }
  return "?";
}

namespace {

// The tube cases start moving after 2 ms at rest and a 1 ms ramp and stop at
// 8 ms: 5 ms at full speed, long enough for a blow-up at the contact line to
// show (the paper's film at eta* = 0.009 needs the whole 60 ms travel: run
// with --time-scale 8 to see it).
std::vector<json> tube(json extra) {
  return {{{"substrate", {{"settle", 0.002}, {"ramp", 0.001}, {"speed", 0.02}}},
           {"time", {{"t_max", 0.008}}},
           {"probes", {{"tube", {{"skip_travel", 5e-5}}}}}},
          std::move(extra)};
}
HardCase make(std::string name, std::string what, std::string scene, std::vector<json> patches,
              Expect e, std::string text = "", double dt_factor = 0, bool quick = false) {
  return {std::move(name),
          std::move(what),
          std::move(scene),
          std::move(patches),
          e,
          std::move(text),
          dt_factor,
          quick};
}
json alpha2(double times_alpha1) {
  return {{"forces", {{"pair_force", {{"alpha2", times_alpha1 * 5.42e-4}}}}}};
}

}  // namespace

std::vector<HardCase> hard_cases() {
  const auto F = Expect::finite_or_diagnosed;
  const json film = {{"forces", {{"interfacial_viscosity", {{"eta_star", 0.009}}}}}};
  json adv = film, rec = film;
  adv["substrate"]["direction"] = "advancing";
  rec["substrate"]["direction"] = "receding";
  std::vector<HardCase> c;
  c.push_back(make("tube_advancing_20mm_s_eta_star_0.009",
                   "the highest substrate speed with the largest eta*, advancing",
                   "capillary_tube.json", tube(adv), F));
  c.push_back(make("tube_receding_20mm_s_eta_star_0.009",
                   "the highest substrate speed with the largest eta*, receding (the paper's film)",
                   "capillary_tube.json", tube(rec), F));
  // The artificial viscosity of the tube scene does not read /material/eta;
  // the laminar (Morris) viscosity does, so eta = 0.185 Pa s is a real force
  // here and sets the viscous time-step limit. eta* at the fig13 ratio 0.075.
  c.push_back(make("tube_eta_0.185_laminar", "the highest bulk viscosity, 0.185 Pa s (Morris)",
                   "capillary_tube.json",
                   tube({{"material", {{"eta", 0.185}}},
                         {"forces",
                          {{"artificial_viscosity", nullptr},
                           {"laminar_viscosity", {{"solid_pairs", 1}}},
                           {"interfacial_viscosity", {{"eta_star", 0.075 * 0.185}}}}}}),
                   F));
  // alpha2 at the ends of the calibrated range 0.3 ... 0.9 alpha1
  // (studies/presets/contact_angle*.json), and beyond it.
  c.push_back(make("sessile_alpha2_0.9_alpha1", "alpha2 at the top of its range: the drop spreads",
                   "sessile_droplet_quick.json", {alpha2(0.9)}, F, "", 0, true));
  c.push_back(make("sessile_alpha2_1.5_alpha1", "alpha2 far above its range: spreading to a film",
                   "sessile_droplet_quick.json", {alpha2(1.5)}, F));
  c.push_back(make("sessile_alpha2_0.3_alpha1",
                   "alpha2 at the bottom of its range: a non-wetting drop",
                   "sessile_droplet_quick.json", {alpha2(0.3)}, F, "", 0, true));
  // alpha2 = 0 alone does not free the drop (the liquid's tension holds it to
  // the wall through the pressure term: 135 deg under 20 g away from the
  // wall); 200 g pulls it off, and the probe must then report no contact.
  c.push_back(
      make("sessile_detaching", "alpha2 = 0 and 200 g away from the substrate",
           "sessile_droplet_quick.json",
           {{{"forces", {{"pair_force", {{"alpha2", 0.0}}}, {"gravity", {{"gy", 1960.0}}}}}}}, F,
           "", 0, true));
  c.push_back(
      make("droplet_16_particles", "a free droplet of 4 x 4 particles", "free_droplet_quick.json",
           {{{"geometry",
              {{"blocks",
                json::array({{{"phase", "liquid"}, {"origin", {0.0, 0.0}}, {"cells", {4, 4}}}})}}},
             {"time", {{"t_max", 0.01}}}}},
           F, "", 0, true));
  c.push_back(make("droplet_fixed_dt_above_cfl", "a fixed dt 5 % above the CFL limit",
                   "free_droplet_quick.json", {{{"time", {{"t_max", 0.005}}}}}, Expect::refused,
                   "/time/dt", 1.05, true));
  c.push_back(make("droplet_fixed_dt_below_cfl", "a fixed dt 5 % below the CFL limit at t = 0",
                   "free_droplet_quick.json", {{{"time", {{"t_max", 0.005}}}}}, F, "", 0.95, true));
  c.push_back(make("droplet_cfl_0.4", "an adaptive dt at CFL factors 0.4 (never settles)",
                   "free_droplet_quick.json",
                   {{{"time", {{"cfl_sound", 0.4}, {"cfl_force", 0.4}}}}}, Expect::warned,
                   "V_max/c over the run's second half", 0, true));
  c.push_back(make("tube_zero_gravity", "the tube without gravity", "capillary_tube.json",
                   tube({{"forces", {{"gravity", nullptr}}}}), Expect::finite));
  c.push_back(make("tube_sound_speed_0.15", "c = 0.15 m/s at 20 mm/s: c < 10 V_max",
                   "capillary_tube.json", tube({{"material", {{"sound_speed", 0.15}}}}),
                   Expect::warned, "weak compressibility", 0, true));
  return c;
}

namespace {

// The scene's main result in words, and whether every measured value is in
// its physical range (angles in [0, 180] deg, gamma finite).
std::pair<std::string, bool> measured_of(const core::Scene& s, const core::RunResult& r) {
  bool bounded = true;
  for (const auto& smp : r.samples)
    for (const auto& [k, v] : smp.values)
      if (k.rfind("theta", 0) == 0 && std::isfinite(v) && (v < 0 || v > 180)) bounded = false;
  auto get = [&](const char* k) {
    const auto it = r.summary.find(k);
    return it == r.summary.end() ? std::nan("") : it->second;
  };
  char buf[160];
  double v = std::nan("");
  const char* what = "";
  if (s.probe<core::DropletProbeSpec>()) v = get("gamma"), what = "gamma %.4g N/m";
  if (s.probe<core::SessileProbeSpec>()) v = get("theta_s"), what = "theta_s %.4g deg";
  if (s.probe<core::TubeProbeSpec>()) {
    v = get("theta_d"), what = "theta_d %.4g deg";
    if (!std::isfinite(v) && !r.samples.empty())
      v = r.samples.back().get("theta_mean"), what = "theta (last sample, not yet stable) %.4g deg";
  }
  if (s.probe<core::DropletProbeSpec>() && !std::isfinite(v) && !core::is_failure(r.reason))
    return {"gamma not measured (too few bulk particles)", bounded};
  if (std::isfinite(v))
    std::snprintf(buf, sizeof buf, what, v);
  else
    std::snprintf(buf, sizeof buf, "no measurement");
  if (s.probe<core::SessileProbeSpec>() || s.probe<core::TubeProbeSpec>())
    if (std::isfinite(v) && (v < 0 || v > 180)) bounded = false;
  return {buf, bounded};
}

}  // namespace

std::vector<HardOutcome> run_hard_cases(const HardOptions& opt, const HardProgress& progress) {
  std::vector<HardCase> cases;
  for (auto& c : hard_cases()) {
    bool take = opt.only.empty() && (!opt.quick || c.quick);
    for (const auto& n : opt.only) take = take || n == c.name;
    if (take) cases.push_back(std::move(c));
  }
  for (const auto& n : opt.only) {
    bool known = false;
    for (const auto& c : cases) known = known || c.name == n;
    if (!known) {
      std::string names;
      for (const auto& c : hard_cases()) names += (names.empty() ? "" : ", ") + c.name;
      throw std::invalid_argument("--case: unknown case '" + n + "'; known: " + names);
    }
  }
  std::vector<HardOutcome> out;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const HardCase& hc = cases[i];
    if (progress) progress(hc, i, cases.size());
    HardOutcome o;
    o.name = hc.name;
    o.what = hc.what;
    o.expect = to_string(hc.expect);
    if (!hc.expect_text.empty()) o.expect += ": " + hc.expect_text;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      json j = core::read_json_file((std::filesystem::path(opt.scenes_dir) / hc.scene).string());
      for (const auto& p : hc.patches) j.merge_patch(p);
      j["name"] = hc.name;
      if (j.contains("time") && j["time"].contains("t_max"))
        j["time"]["t_max"] = j["time"]["t_max"].get<double>() * opt.time_scale;
      if (opt.threads) j["threads"] = opt.threads;
      if (j.contains("output")) j.erase("output");  // no VTK frames from a self-test
      core::Scene scene = core::parse_scene(j);
      if (hc.dt_factor > 0) {
        const core::Simulation<2> probe(scene);
        scene.time.dt = hc.dt_factor * probe.dt_limits().min();
      }
      core::Simulation<2> sim(scene);
      const core::RunResult r = sim.run();
      o.termination = core::to_string(r.reason);
      o.detail = r.detail;
      o.warnings = r.warnings;
      o.steps = r.steps;
      o.t = r.t;
      o.particles = r.particles;
      for (const char* k : {"max_mach", "max_compression", "min_dt", "max_dt", "mach_late_median"})
        if (const auto it = r.summary.find(k); it != r.summary.end()) o.diagnostics[k] = it->second;
      const auto [measured, bounded] = measured_of(scene, r);
      o.measured = measured;
      if (core::is_failure(r.reason))
        o.outcome = "diagnosed";
      else if (!bounded)
        o.outcome = "unbounded";  // a finite result out of its physical range: garbage
      else
        o.outcome = r.warnings.empty() ? "finite" : "warned";
      bool warned_as_expected = false;
      for (const auto& w : r.warnings)
        warned_as_expected = warned_as_expected || w.find(hc.expect_text) != std::string::npos;
      switch (hc.expect) {
        case Expect::finite:
          o.ok = o.outcome == "finite" || o.outcome == "warned";
          break;
        case Expect::diagnosed:
          o.ok = o.outcome == "diagnosed";
          break;
        case Expect::finite_or_diagnosed:
          o.ok = o.outcome != "unbounded";
          break;
        case Expect::warned:
          o.ok = (o.outcome == "warned" && warned_as_expected) || o.outcome == "diagnosed";
          break;
        case Expect::refused:
          o.ok = false;  // it ran
          break;
      }
    } catch (const core::SceneError& e) {
      o.outcome = "refused";
      o.termination = "refused";
      o.detail = e.what();
      o.ok = hc.expect == Expect::refused && e.path() == hc.expect_text;
    } catch (const std::exception& e) {
      o.outcome = "error";
      o.termination = "error";
      o.detail = e.what();
      o.ok = false;
    }
    o.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    out.push_back(std::move(o));
  }
  return out;
}

json to_json(const HardOutcome& o) {
  return {{"case", o.name},
          {"what", o.what},
          {"expect", o.expect},
          {"outcome", o.outcome},
          {"ok", o.ok},
          {"termination", o.termination},
          {"detail", o.detail},
          {"measured", o.measured},
          {"warnings", o.warnings},
          {"steps", o.steps},
          {"t", o.t},
          {"particles", o.particles},
          {"wall_s", o.wall_s},
          {"diagnostics", o.diagnostics}};
}

}  // namespace dca::studies
