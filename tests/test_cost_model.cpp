// The study cost model (studies/cost_model.hpp): what dca study --plan
// predicts for a run, held against the run itself. Steps are deterministic, so
// they are checked; wall times are the machine's and only have to exist.
#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "core/scene_io/scene_json.hpp"
#include "core/simulation.hpp"
#include "studies/cost_model.hpp"

using namespace dca::core;
using dca::studies::CostModel;
using dca::studies::RunCost;

namespace {

// CI-sized (the capillary-tube test's short run); `more` is applied last.
Scene short_tube(const std::vector<std::string>& more) {
  std::vector<std::string> sets{"substrate.speed=0.13", "substrate.settle=3e-4", "substrate.ramp=0",
                                "substrate.travel=1.5e-4", "probes.tube.skip_travel=0"};
  sets.insert(sets.end(), more.begin(), more.end());
  return load_scene(DCA_SOURCE_DIR "/scenes/capillary_tube_friction.json", sets);
}

}  // namespace

TEST_CASE("CostModel: a tube run's end time and steps are predicted", "[study][plan]") {
  const Scene s = short_tube({});
  CostModel model;
  const RunCost c = model.estimate(s, 1);
  Simulation<2> sim(s);
  CHECK(c.t_end == sim.t_end());
  CHECK_FALSE(c.steady_stop);
  const RunResult r = sim.run();
  REQUIRE(r.reason == Termination::time_limit);
  // The sound limit at the substrate's speed: within 30 % of the run's steps
  // (the bound for the plan's time), here within 10 %.
  CAPTURE(c.steps, r.steps, c.dt);
  CHECK(c.steps == Approx(static_cast<double>(r.steps)).epsilon(0.1));
  CHECK(c.step_s > 0);
  CHECK(c.wall_s == Approx(c.steps * c.step_s));
  // A second run of the same group reuses the timing; a faster substrate
  // ends sooner and takes fewer steps.
  const RunCost f = model.estimate(short_tube({"substrate.speed=0.26"}), 1);
  CHECK(f.step_s == c.step_s);
  CHECK(f.t_end < c.t_end);
  CHECK(f.steps < c.steps);
}

TEST_CASE("CostModel: steady stops, inertia scaling and a fixed dt", "[study][plan]") {
  CostModel model;
  CHECK(model.estimate(short_tube({"probes.tube.stop_stderr=0.5"}), 1).steady_stop);
  // Inertia scaling k = 4 halves the sound speed the run uses (3 -> 1.5 m/s):
  // cfl_sound h / (c / 2 + v) at the substrate's 0.13 m/s, h = 75 um.
  CHECK(model.estimate(short_tube({"numerics.mass_scaling=4"}), 1).dt ==
        Approx(0.25 * 75e-6 / (1.5 + 0.13)).epsilon(1e-9));
  const RunCost fixed = model.estimate(short_tube({"time.dt=2e-6"}), 1);
  CHECK(fixed.dt == 2e-6);
  CHECK(fixed.steps == Approx(fixed.t_end / 2e-6).margin(1));
}

TEST_CASE("CostModel: a steady stop is expected at the earliest the rule can fire",
          "[study][plan]") {
  // A loose bound, so that the stop fires about as soon as the rule allows.
  const Scene s = short_tube({"probes.tube.stop_stderr=45", "probes.tube.every=5",
                              "probes.tube.stop_min_samples=10", "probes.tube.skip_travel=5e-5"});
  CostModel model;
  const RunCost c = model.estimate(s, 1);
  REQUIRE(c.steady_stop);
  // settle + skip_travel / speed + stop_min_samples * every * dt (no ramp, no window).
  CHECK(c.t_stop == Approx(3e-4 + 5e-5 / 0.13 + 10 * 5 * c.dt).epsilon(1e-12));
  CHECK(c.t_stop < c.t_end);
  CHECK(c.steps < c.steps_max);
  CHECK(c.wall_max_s == Approx(c.steps_max * c.step_s));
  Simulation<2> sim(s);
  const RunResult r = sim.run();
  REQUIRE(r.reason == Termination::steady);
  // The rule cannot fire before its earliest time; with this bound it fires
  // within a few samples of it (the contact line's speed must settle first).
  CAPTURE(c.steps, r.steps, c.steps_max);
  CHECK(static_cast<double>(r.steps) >= 0.9 * c.steps);
  CHECK(static_cast<double>(r.steps) <= 1.3 * c.steps);
}

TEST_CASE("CostModel: a scene the engine refuses gets no estimate, not an exception",
          "[study][plan]") {
  CostModel model;
  const RunCost c = model.estimate(short_tube({"time.dt=1e-3"}), 1);  // far above the CFL limit
  CHECK_FALSE(c.error.empty());
  CHECK(c.wall_s == 0);
}
