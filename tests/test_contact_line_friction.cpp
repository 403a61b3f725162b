// Contact-line friction (core/forces/contact_line_friction.hpp) and the contact
// lines it acts on (core/contact_lines.hpp): the tube's two lines are found
// where the liquid meets each wall at its free surface, their speed along the
// wall is measured relative to the wall, the law's force is what the scene sets,
// and bad parameters name their field.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "core/contact_lines.hpp"
#include "core/errors.hpp"
#include "core/scene_io/scene_json.hpp"
#include "core/simulation.hpp"

using namespace dca::core;

namespace {

Scene tube(std::vector<std::string> sets = {}) {
  sets.insert(sets.begin(), {"forces.contact_line_friction.zeta=0", "geometry.jitter=0"});
  return load_scene(std::string(DCA_SOURCE_DIR) + "/scenes/capillary_tube_friction.json", sets);
}

}  // namespace

TEST_CASE("ContactLines: the tube's two lines sit at the top of the column on each wall",
          "[contact_line]") {
  const Scene s = tube();
  Simulation<2> sim(s);
  const auto& lines = sim.contact_lines().lines();
  REQUIRE(lines.size() == 2);
  const double L0 = s.resolution.L0;
  int left = 0, right = 0;
  for (const auto& l : lines) {
    CAPTURE(l.centroid.transpose(), l.normal.transpose(), l.members.size());
    // The column's top is at 0.25 + 1.8 mm; the walls' faces at 0.25 and 1.45 mm.
    CHECK(std::abs(l.centroid[1] - 2.05e-3) < 5 * L0);
    if (l.normal[0] > 0.99) {
      ++left;
      CHECK(l.centroid[0] < 0.25e-3 + 2 * L0);
    }
    if (l.normal[0] < -0.99) {
      ++right;
      CHECK(l.centroid[0] > 1.45e-3 - 2 * L0);
    }
    CHECK(!l.members.empty());
    CHECK_FALSE(l.has_speed);  // one state: no history yet
  }
  CHECK(left == 1);
  CHECK(right == 1);
}

TEST_CASE("ContactLines: a line's speed is its slope along the wall, relative to the wall",
          "[contact_line]") {
  const Scene s = tube();
  Simulation<2> sim(s);
  const Particles<2> base = sim.particles();
  const WallFrames<2> frames = sim.wall_frames();
  const double L0 = s.resolution.L0, v = 0.05;  // the liquid moves up at 5 cm/s
  const ContactLineRule rule{0.85 * s.material.rho0, 1.5 * L0, 1e-3, L0};
  for (const double w : {0.0, 0.02}) {  // the walls at rest, then moving up at 2 cm/s
    ContactLineTracker<2> tracker;
    CellList<2> cells;
    for (int k = 0; k <= 10; ++k) {
      const double t = k * 1e-4;
      Particles<2> p = base;
      for (std::size_t i = 0; i < p.size(); ++i) {
        if (p.phase[i] == Phase::liquid) p.x[i][1] += v * t;
        if (p.phase[i] == Phase::solid) p.v[i] = Vec<2>(0.0, w);
      }
      cells.build(p, 9 * L0, 2);
      tracker.update(p, cells, frames, rule, t);
    }
    const auto& lines = tracker.lines();
    REQUIRE(lines.size() == 2);
    for (const auto& l : lines) {
      CAPTURE(w, l.tangent.transpose(), l.v);
      REQUIRE(l.has_speed);
      // A rigid shift keeps the region's members, so the slope is exact to round-off.
      CHECK(l.v * l.tangent[1] == Approx(v - w).margin(1e-9));
      CHECK(l.v_wall * l.tangent[1] == Approx(w).margin(1e-12));
    }
  }
}

TEST_CASE("ContactLineFriction: the linear and the sinh law", "[contact_line]") {
  ContactLineFriction f{0.6, 0.0, 0.85, 1.5, 1e-3};
  CHECK(f.force(0.02) == Approx(-0.012).epsilon(1e-15));
  CHECK(f.force(-0.02) == Approx(0.012).epsilon(1e-15));
  f.v_star = 0.1;  // linear well below v_star, logarithmic above
  CHECK(f.force(1e-4) == Approx(-0.6 * 1e-4).epsilon(1e-6));
  CHECK(f.force(10.0) == Approx(-0.6 * 0.1 * std::asinh(100.0)).epsilon(1e-15));
}

TEST_CASE("ContactLineFriction: bad parameters name the field and the range",
          "[contact_line][errors]") {
  CHECK_THROWS_WITH(
      tube({"forces.contact_line_friction.zeta=-1"}),
      Catch::Contains("/forces/contact_line_friction/zeta") && Catch::Contains("[0, 10000]"));
  CHECK_THROWS_WITH(tube({"forces.contact_line_friction.speed_window=0"}),
                    Catch::Contains("/forces/contact_line_friction/speed_window"));
  CHECK_THROWS_WITH(tube({"forces.contact_line_friction.sliding=1"}),
                    Catch::Contains("/forces/contact_line_friction"));
  Scene s = tube();
  s.periodic_x = std::array<double, 2>{-1e-3, 3e-3};
  CHECK_THROWS_WITH(Simulation<2>(s), Catch::Contains("/forces/contact_line_friction") &&
                                          Catch::Contains("periodic_x"));
}
