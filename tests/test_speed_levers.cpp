// Speed levers that must not change the model: mass (inertia) scaling keeps
// every force, so each acceleration falls by exactly k and the stable dt grows
// by about sqrt(k); the tube's steady stop ends a run once theta_d is steady.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "core/scene_io/scene_json.hpp"
#include "core/simulation.hpp"

using namespace dca::core;

namespace {
Scene tube(std::vector<std::string> sets) {
  sets.insert(sets.begin(), {"substrate.settle=0", "substrate.ramp=0", "substrate.speed=0.13"});
  return load_scene(std::string(DCA_SOURCE_DIR) + "/scenes/capillary_tube.json", sets);
}
}  // namespace

TEST_CASE("MassScaling: every acceleration falls by k, dt grows by sqrt(k)", "[levers]") {
  // The substrate moves from t = 0, so the viscosity already acts on the wall pairs.
  const double k = 16;
  Simulation<2> a(tube({}));
  Simulation<2> b(tube({"numerics.mass_scaling=16"}));
  const auto& pa = a.particles();
  const auto& pb = b.particles();
  REQUIRE(pa.size() == pb.size());
  double err = 0, scale = 0;
  for (std::size_t i = 0; i < pa.size(); ++i) {
    REQUIRE(pa.id[i] == pb.id[i]);  // same sort: same positions
    err = std::max(err, (k * pb.a[i] - pa.a[i]).norm());
    scale = std::max(scale, pa.a[i].norm());
  }
  CAPTURE(err / scale);
  CHECK(err / scale < 1e-12);
  // dt: the force limit scales by sqrt(k) exactly, the sound limit nearly
  // (c / sqrt(k) + v_max against c + v_max).
  const double ratio = b.dt_limits().min() / a.dt_limits().min();
  CAPTURE(ratio);
  CHECK(ratio == Approx(std::sqrt(k)).epsilon(0.1));
  // The substrate's Reynolds number at 16 x the density exceeds 0.1: warned.
  bool warned = false;
  for (const auto& w : b.warnings()) warned |= w.find("Reynolds") != std::string::npos;
  CHECK(warned);
}

TEST_CASE("TubeSteadyStop: a run stops once theta_d's standard error is below the bound",
          "[levers]") {
  // Stable from the first samples (short speed window, any speed), a loose
  // bound: the run must end by the steady stop, with the minimum sample count.
  Scene s = tube({"probes.tube.stop_stderr=45", "probes.tube.stop_min_samples=6",
                  "probes.tube.skip_travel=0", "probes.tube.speed_window=3e-4",
                  "probes.tube.speed_tol=10", "probes.tube.every=10"});
  s.threads = 2;
  Simulation<2> sim(s);
  const RunResult r = sim.run();
  CHECK(r.reason == Termination::steady);
  CHECK(r.summary.at("samples") >= 6);
  CHECK(std::isfinite(r.summary.at("theta_d")));
  CHECK(r.t < 0.5 * sim.t_end());
}
