// Walls and slip (docs/model.md, "Walls and slip"): the wall frame of each solid
// particle, blocks given by size, and the navier wall's slip length in the
// periodic Couette channel against the one set.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "core/run_result.hpp"
#include "core/scene_io/scene_json.hpp"
#include "core/simulation.hpp"

using namespace dca::core;

namespace {

Scene scene_from(const std::string& file, std::vector<std::string> sets = {}) {
  return load_scene(std::string(DCA_SOURCE_DIR) + "/scenes/" + file, sets);
}

}  // namespace

TEST_CASE("WallFrame: each channel wall faces the gap, depth from its surface", "[walls]") {
  const Scene s = scene_from("slip_couette_periodic.json", {"resolution.L0=5e-5"});
  Simulation<2> sim(s);
  const auto& p = sim.particles();
  const auto& f = sim.wall_frames();
  REQUIRE(f.depth.size() == p.size());
  int bottom = 0, top = 0;
  bool ok = true;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto id = p.id[i];
    if (p.phase[i] == Phase::liquid) {
      ok = ok && f.normal[id].isZero();
      continue;
    }
    const double y = p.x[i][1];
    if (y < 5e-4) {  // the fixed wall below the gap: surface y = 0.5 mm
      ++bottom;
      ok = ok && f.normal[id] == Vec<2>(0, 1) && std::abs(f.depth[id] - (5e-4 - y)) < 1e-15;
    } else {  // the moving wall above: surface y = 1 mm
      ++top;
      ok = ok && f.normal[id] == Vec<2>(0, -1) && std::abs(f.depth[id] - (y - 1e-3)) < 1e-15;
    }
  }
  CHECK(ok);
  CHECK(bottom == 60 * 10);
  CHECK(top == 60 * 10);
}

TEST_CASE("WallFrame: the tube's walls face the liquid column", "[walls]") {
  const Scene s = scene_from("capillary_tube_laminar.json",
                             {"forces.laminar_viscosity.wall=navier", "substrate.speed=0"});
  Simulation<2> sim(s);
  const auto& p = sim.particles();
  const auto& f = sim.wall_frames();
  bool ok = true;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.phase[i] != Phase::solid) continue;
    const auto id = p.id[i];
    const Vec<2> x = p.x[i];
    Vec<2> want;
    if (x[0] < 2.5e-4)
      want = {1, 0};  // left wall: its inner face at x = 0.25 mm
    else if (x[0] > 1.45e-3)
      want = {-1, 0};  // right wall: its inner face at x = 1.45 mm
    else
      want = {0, 1};  // the bottom between them: its top face at y = 0.25 mm
    ok = ok && f.normal[id] == want;
  }
  CHECK(ok);
}

TEST_CASE("Blocks by size: the same physical scene at another L0", "[walls]") {
  const Scene a = scene_from("slip_couette_periodic.json", {"resolution.L0=5e-5"});
  const Scene b = scene_from("slip_couette_periodic.json", {"resolution.L0=2.5e-5"});
  REQUIRE(a.blocks.size() == b.blocks.size());
  for (std::size_t k = 0; k < a.blocks.size(); ++k) {
    CHECK(b.blocks[k].cells[0] == 2 * a.blocks[k].cells[0]);
    CHECK(b.blocks[k].cells[1] == 2 * a.blocks[k].cells[1]);
  }
  // Written back by size, so the resolved scene reads again the same.
  const Scene c = parse_scene(scene_to_json(a));
  CHECK(c.blocks[1].cells == a.blocks[1].cells);
  CHECK(scene_to_json(c) == scene_to_json(a));
}

TEST_CASE("Navier wall: the periodic Couette channel holds the slip length it is given",
          "[walls]") {
  // L0 = 50 um: 99.87 um measured for Ls = 100 um, -0.05 um for no slip
  // (docs/results/slip_channel.md); the target is 10 % + 0.2 L0.
  for (double ls : {0.0, 1e-4}) {
    CAPTURE(ls);
    const Scene s = scene_from(
        "slip_couette_periodic.json",
        {"resolution.L0=5e-5", "slip_length=" + std::to_string(ls), "probes.slip.pooled=1"});
    Simulation<2> sim(s);
    const RunResult r = sim.run();
    const double measured = r.summary.at("slip_length_measured");
    CHECK(std::abs(measured - ls) <= 0.1 * ls + 0.2 * 5e-5);
    // The fit of the window's pooled profile: the same channel, the same slip.
    const double pooled = r.summary.at("slip_length_pooled");
    CHECK(std::abs(pooled - ls) <= 0.1 * ls + 0.2 * 5e-5);
  }
}
