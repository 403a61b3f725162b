// Solid walls and the sessile droplet (issue "Wetting"): penetration is caught,
// a wall holds liquid, and the static angle falls as the adhesion alpha2 grows.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "core/scene_io/scene_json.hpp"
#include "core/simulation.hpp"
#include "studies/contact_angle.hpp"

using namespace dca::core;

namespace {

Scene sessile(std::vector<std::string> sets = {}) {
  return load_scene(DCA_SOURCE_DIR "/scenes/sessile_droplet_quick.json", sets);
}

}  // namespace

TEST_CASE("Penetration: a liquid particle inside a solid block stops the run", "[wetting]") {
  // A liquid block overlapping the substrate: the first state check must name it.
  // A scene file with overlapping blocks is refused when it is read, so the
  // overlap is made in the parsed scene, as a moving block could make it.
  Scene s =
      sessile({"geometry.blocks=[{\"phase\":\"solid\",\"cells\":[40,10]},"
               "{\"phase\":\"liquid\",\"origin\":[2.5e-4,2.5e-4],\"cells\":[8,8]}]",
               "time.t_max=0.001"});
  s.blocks[1].origin[1] = 2.0e-4;
  Simulation<2> sim(s);
  const RunResult r = sim.run();
  CHECK(r.reason == Termination::penetration);
  CHECK(r.detail.find("entered a solid") != std::string::npos);
  CHECK(r.steps <= 1);
}

TEST_CASE("Wall: a liquid slab resting on a wall stays out of it", "[wetting]") {
  // 40 x 8 slab on a 10-layer wall, gravity and adhesion on, 3 ms (~500 steps):
  // the wall force and the floored wall pressure must keep every particle out.
  // The wall (100 cells) is wide enough that the spreading slab stays on top.
  Scene s =
      sessile({"geometry.blocks=[{\"phase\":\"solid\",\"cells\":[100,10]},"
               "{\"phase\":\"liquid\",\"origin\":[7.5e-4,2.5e-4],\"cells\":[40,8]}]",
               "time.t_max=0.003", "stop.steady.t_min=1"});
  Simulation<2> sim(s);
  const RunResult r = sim.run();
  INFO(r.detail);
  CHECK(r.reason == Termination::time_limit);
  // Independent of the engine's own detector: no liquid inside the wall's extent.
  const double L0 = s.resolution.L0;
  std::size_t inside = 0;
  for (std::size_t i = 0; i < sim.particles().size(); ++i) {
    const auto& x = sim.particles().x[i];
    if (sim.particles().phase[i] == Phase::liquid && x[0] > 0 && x[0] < 100 * L0 && x[1] < 10 * L0)
      ++inside;
  }
  CHECK(inside == 0);
}

TEST_CASE("SessileDroplet: theta_s falls as alpha2 rises", "[wetting][physics]") {
  // Bao et al. Fig. 4b: hydrophobic to hydrophilic with growing alpha2. Three
  // well-separated values keep it CI-sized; measured (README) the quick drop
  // spans 105 to 21 degrees over 0.3 ... 0.9 alpha1.
  const Scene base = sessile();
  const double a1 = base.forces.pair_force->strengths.alpha1;
  const auto res =
      dca::studies::calibrate_contact_angle(base, {0.3 * a1, 0.6 * a1, 0.9 * a1}, std::nullopt);
  for (std::size_t k = 0; k < res.points.size(); ++k) {
    const auto& p = res.points[k];
    INFO("alpha2 " << p.alpha2 << " theta_s " << p.theta_s << " (" << p.theta_left << ", "
                   << p.theta_right << ") " << p.termination);
    REQUIRE(std::isfinite(p.theta_s));
    if (k > 0)
      CHECK(p.theta_s < res.points[k - 1].theta_s - 10.0);  // well beyond the 2-5 deg scatter
  }
  CHECK(res.geometry == "sessile");
  CHECK(res.points.front().theta_s > 90.0);  // 0.3 alpha1 is hydrophobic
  CHECK(res.points.back().theta_s < 45.0);   // 0.9 alpha1 wets
}

TEST_CASE("SessileDroplet: a droplet on a substrate settles", "[wetting][physics]") {
  // With the symmetric wall pressure the quick drop comes to rest: measured
  // v_rms ~1e-4 m/s after 15 ms (the mirrored-pressure variant stays at ~0.1 m/s,
  // the capillary speed scale is ~1 m/s). 5e-3 m/s is a settled drop.
  Scene s = sessile({"time.t_max=0.015", "stop.steady.t_min=1"});
  const RunResult r = Simulation<2>(s).run();
  REQUIRE(r.reason == Termination::time_limit);
  REQUIRE(!r.samples.empty());
  CHECK(r.samples.back().get("v_rms") < 5e-3);
  CHECK(r.summary.at("theta_std") < 2.0);  // degrees, over the last window
}

TEST_CASE("Solids: a moving solid block follows its prescribed velocity", "[wetting]") {
  // The tube's substrate moves at a set speed whatever the liquid does: after
  // N steps every solid particle has moved by v t exactly (to round-off), and
  // the penetration test follows the moving block.
  Scene s =
      sessile({"geometry.blocks=[{\"phase\":\"solid\",\"cells\":[40,10],\"velocity\":[0.0,0.01]},"
               "{\"phase\":\"liquid\",\"origin\":[2.5e-4,2.5e-4],\"cells\":[16,8]}]",
               "time.t_max=1"});
  Simulation<2> sim(s);
  std::vector<double> y0(sim.particles().size());
  for (std::size_t i = 0; i < sim.particles().size(); ++i)
    y0[sim.particles().id[i]] = sim.particles().x[i][1];
  for (int k = 0; k < 100; ++k) REQUIRE(sim.step());
  const double shift = 0.01 * sim.time();
  for (std::size_t i = 0; i < sim.particles().size(); ++i)
    if (sim.particles().phase[i] == Phase::solid)
      REQUIRE(sim.particles().x[i][1] - y0[sim.particles().id[i]] == Approx(shift).epsilon(1e-9));
  CHECK(shift > 0);
}

TEST_CASE("Gentle start: damping the first ms calms the lattice's release", "[wetting]") {
  // Measured on the quick drop over 400 steps: V_max/c 1.36 and 29 % compression
  // from the bare lattice, 0.25 and 8 % with time.relax = 2 ms at relax_tau 5 us.
  auto peak = [](const char* relax) {
    Scene s = sessile({"time.max_steps=400", std::string("time.relax=") + relax});
    const RunResult r = Simulation<2>(s).run();
    return std::make_pair(r.summary.at("max_mach"), r.summary.at("max_compression"));
  };
  const auto off = peak("0"), on = peak("0.002");
  CHECK(on.first < 0.5 * off.first);
  CHECK(on.second < 0.5 * off.second);
  // Off, the scene keeps its run identity: the keys are not written.
  CHECK_FALSE(dca::core::scene_to_json(sessile()).at("time").contains("relax"));
  CHECK(dca::core::scene_to_json(sessile({"time.relax=0.002"})).at("time").contains("relax"));
}
