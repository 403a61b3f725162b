// The physics version (core/physics_version.hpp) against short reference runs:
// a droplet, a sessile drop, and three capillary tubes with the substrate
// moving (the paper's forces; the laminar viscosity with the first_layer
// interfacial weight; the friction configuration at zeta = 1.2 Pa s), a few
// hundred steps each. Their results are stored in
// tests/data/physics_reference.json under the physics version that produced
// them; while that version is current the runs must reproduce them, so a change
// that moves any result cannot land without raising the version (which changes
// every run hash, so stores stop reusing runs of the old model).
//
// The comparison is on smooth aggregates of the final state (kinetic energy,
// centroid, mean velocity, density and pressure, simulated time) within 1e-6.
// Another compiler or vector width changes the order of floating-point sums,
// i.e. perturbs the state at round-off. Measured here: from a perfect lattice a
// 1e-15 change of alpha1 moved the droplet's kinetic energy by 3e-3 after 400
// steps (lattice pairs sit exactly at the kernel's cut-off, where the
// truncated Gaussian jumps by e^-9, and round-off decides which side they are
// on), so the runs start from a jittered lattice (0.05 L0, fixed seed), where
// the same change moves no aggregate by more than 2e-9 (the slip channel was
// left out: there a 1e-12 change of eta still moved the kinetic energy by
// 3e-6). The second test case checks both sides of the tolerance on every run:
// a round-off-sized change (1e-14 relative in one coefficient) stays 10 times
// inside it, a 1e-4 change lands 10 times outside.
//
// After a deliberate physics change: raise kPhysicsVersion, then regenerate the
// file with
//   DCA_WRITE_PHYSICS_REFERENCE=1 build/tests/dca_tests "Physics version: short*"
// and commit both (docs/design.md, "The physics version").
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>

#include "core/physics_version.hpp"
#include "core/scene_io/scene_json.hpp"
#include "core/simulation.hpp"

using nlohmann::json;

namespace {

const std::string kSource = DCA_SOURCE_DIR;
const std::string kReference = kSource + "/tests/data/physics_reference.json";
constexpr double kRelTol = 1e-6;

struct ReferenceRun {
  const char* name;
  const char* scene;
  std::vector<std::string> sets;
  const char* knob;  // a coefficient the sensitivity check perturbs
};

// Each a few hundred steps (one thread, 1-4 s each here in Release).
const std::vector<ReferenceRun>& reference_runs() {
  static const std::vector<ReferenceRun> runs{
      {"droplet",
       "scenes/free_droplet_quick.json",
       {"time.max_steps=400", "geometry.jitter=0.05", "geometry.seed=1"},
       "alpha1"},
      {"sessile",
       "scenes/sessile_droplet_quick.json",
       {"time.max_steps=300", "geometry.jitter=0.05", "geometry.seed=1"},
       "alpha1"},
      {"tube",
       "scenes/capillary_tube.json",
       {"time.max_steps=200", "substrate.settle=0", "substrate.ramp=0.0002", "speed=0.05",
        "geometry.jitter=0.05", "geometry.seed=1"},
       "alpha1"},
      {"tube_laminar_first_layer",
       "scenes/capillary_tube_laminar.json",
       {"time.max_steps=200", "substrate.settle=0", "substrate.ramp=0.0002", "speed=0.05",
        "geometry.jitter=0.05", "geometry.seed=1",
        "forces.interfacial_viscosity.weight=first_layer"},
       "eta"},
      // The contact-line friction acts from a quarter of its speed window: 75 us here, after
      // about 15 of the 150 steps (it changes the run's time by 9 %). Longer runs amplify
      // round-off past the tenth of the tolerance it may take (a 1e-14 change of alpha1:
      // 2.3e-7 after 300 steps with the rows sorted by x, 1.2e-7 after 250 and 1.1e-7 after
      // 200 with each pair taken once; 1.2e-8 now, and a 1e-4 change gives 3.5e-4).
      {"tube_friction",
       "scenes/capillary_tube_friction.json",
       {"time.max_steps=150", "substrate.settle=0", "substrate.ramp=0.0002", "speed=0.05",
        "geometry.jitter=0.05", "geometry.seed=1", "zeta=1.2",
        "forces.contact_line_friction.speed_window=3e-4"},
       "alpha1"},
  };
  return runs;
}

// Smooth aggregates of the liquid's final state, each with the scale its
// difference is judged against (relative, or an absolute scale for values
// that may be near zero).
json aggregates(const ReferenceRun& r, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> sets = r.sets;
  sets.insert(sets.end(), extra.begin(), extra.end());
  sets.emplace_back("threads=1");
  dca::core::Simulation<2> sim(dca::core::load_scene(kSource + "/" + r.scene, sets));
  const auto res = sim.run();
  const auto& p = sim.particles();
  double mass = 0, ke = 0, cx = 0, cy = 0, vx = 0, vy = 0, rho = 0, pr = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.phase[i] != dca::core::Phase::liquid) continue;
    const double m = p.m[i];
    mass += m, ++n;
    ke += 0.5 * m * p.v[i].squaredNorm();
    cx += m * p.x[i][0], cy += m * p.x[i][1];
    vx += m * p.v[i][0], vy += m * p.v[i][1];
    rho += p.rho[i], pr += p.p[i];
  }
  const double L0 = sim.scene().resolution.L0;
  const double v_rms = std::sqrt(2 * ke / mass);
  return {{"steps", res.steps},
          {"t", res.t},
          {"kinetic_energy", ke},
          {"centroid_x_over_L0", cx / mass / L0},
          {"centroid_y_over_L0", cy / mass / L0},
          {"mean_vx_over_vrms", vx / mass / v_rms},
          {"mean_vy_over_vrms", vy / mass / v_rms},
          {"mean_rho", rho / static_cast<double>(n)},
          {"mean_pressure", pr / static_cast<double>(n)}};
}

// Relative difference, except for the centroid and mean velocity, which are
// measured in units (L0, v_rms) that make an absolute 1e-6 meaningful; the
// pressure against c^2 rho0-sized scales is judged relative to its own size
// with a floor of 1 Pa (a drop at rest has a mean pressure near zero).
double deviation(const std::string& key, double a, double b) {
  if (key.find("_over_") != std::string::npos) return std::abs(a - b);
  const double scale = key == "mean_pressure" ? std::max(std::abs(b), 1.0) : std::abs(b);
  return std::abs(a - b) / std::max(scale, 1e-300);
}

}  // namespace

TEST_CASE("Physics version: short reference runs reproduce their stored results",
          "[physics_version]") {
  if (std::getenv("DCA_WRITE_PHYSICS_REFERENCE")) {
    json out = {{"physics_version", dca::core::kPhysicsVersion}, {"runs", json::object()}};
    for (const auto& r : reference_runs()) {
      out["runs"][r.name] = {{"scene", r.scene}, {"set", r.sets}, {"values", aggregates(r)}};
    }
    std::ofstream(kReference) << out.dump(2) << "\n";
    WARN("wrote " << kReference);
    return;
  }
  std::ifstream in(kReference);
  REQUIRE(in.good());
  const json ref = json::parse(in);
  INFO(
      "tests/data/physics_reference.json holds physics version "
      << ref.at("physics_version") << ", the engine is at " << dca::core::kPhysicsVersion
      << ": regenerate the file (see tests/test_physics_version.cpp) in the commit that raised it");
  REQUIRE(ref.at("physics_version") == dca::core::kPhysicsVersion);
  for (const auto& r : reference_runs()) {
    const json& stored = ref.at("runs").at(r.name);
    REQUIRE(stored.at("scene") == r.scene);
    REQUIRE(stored.at("set") == r.sets);
    const json now = aggregates(r);
    for (const auto& [key, value] : stored.at("values").items()) {
      INFO(r.name << ": " << key << " now " << now.at(key).dump() << ", stored " << value.dump()
                  << ". A result moved without a new physics version: if the change is meant, "
                     "raise kPhysicsVersion (core/physics_version.hpp) and regenerate the file");
      if (key == "steps") {
        CHECK(now.at(key) == value);
      } else {
        CHECK(deviation(key, now.at(key).get<double>(), value.get<double>()) <= kRelTol);
      }
    }
  }
}

TEST_CASE("Physics version: round-off stays inside the tolerance, a 1e-4 change does not",
          "[physics_version]") {
  for (const auto& r : reference_runs()) {
    const json base = aggregates(r);
    const auto scene = dca::core::load_scene(kSource + "/" + r.scene, r.sets);
    const double value = std::string(r.knob) == "alpha1" ? scene.forces.pair_force->strengths.alpha1
                                                         : scene.material.eta;
    auto largest_for = [&](double relative) {
      char set[80];
      std::snprintf(set, sizeof set, "%s=%.17g", r.knob, value * (1 + relative));
      const json moved = aggregates(r, {set});
      double largest = 0;
      for (const auto& [key, v] : base.items())
        if (key != "steps")
          largest = std::max(largest, deviation(key, moved.at(key).get<double>(), v.get<double>()));
      return largest;
    };
    const double round_off = largest_for(1e-14), change = largest_for(1e-4);
    INFO(r.name << ": largest deviation for " << r.knob << " x (1 + 1e-14): " << round_off
                << ", x (1 + 1e-4): " << change);
    CHECK(round_off < kRelTol / 10);
    CHECK(change > 10 * kRelTol);
  }
}
