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
        if (p.phase[i] == Phase::liquid) p.x[i][1] += v * t, p.v[i] = Vec<2>(0.0, v);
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
      // The members slide with the column: their speed now and over the window is the line's.
      CHECK(l.u * l.tangent[1] == Approx(v - w).margin(1e-12));
      CHECK(l.u_mean * l.tangent[1] == Approx(v - w).margin(1e-12));
    }
  }
}

TEST_CASE("ContactLineFriction: the linear and the sinh law", "[contact_line]") {
  ContactLineFriction f{0.6, 0.0, 0.85, 1.5, 1e-3, 0.0, 1.0};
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

TEST_CASE("ContactLinePinning: a threshold force from the hysteresis window", "[contact_line]") {
  const ContactLinePinning pin{60.0, 70.0, 0.259, 1e-3};
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  const double f = 0.259 * (std::cos(60 * kDeg) - std::cos(70 * kDeg)) / 2;
  CHECK(pin.f_pin() == Approx(f).epsilon(1e-14));
  // A moving line feels the threshold whatever its speed and direction ...
  CHECK(pin.force(0.05) == Approx(-f).epsilon(1e-14));
  CHECK(pin.force(-2e-3) == Approx(f).epsilon(1e-14));
  // ... and below v_pin a force linear in the speed, none at rest.
  CHECK(pin.force(2.5e-4) == Approx(-0.25 * f).epsilon(1e-14));
  CHECK(pin.force(0.0) == 0.0);
  // An equilibrium angle at the window's cosine midpoint advances at theta_a.
  const double cos_s = (std::cos(60 * kDeg) + std::cos(70 * kDeg)) / 2;
  CHECK(std::acos(cos_s - pin.f_pin() / 0.259) / kDeg == Approx(70.0).epsilon(1e-12));
  CHECK(std::acos(cos_s + pin.f_pin() / 0.259) / kDeg == Approx(60.0).epsilon(1e-12));
}

TEST_CASE("ContactLinePinning: bad windows name the field", "[contact_line][errors]") {
  const std::string on = "forces.contact_line_pinning={\"theta_r\":65,\"theta_a\":75}";
  CHECK_NOTHROW(tube({on}));
  CHECK_THROWS_WITH(
      tube({on, "forces.contact_line_pinning.theta_r=80"}),
      Catch::Contains("/forces/contact_line_pinning/theta_r") && Catch::Contains("theta_a"));
  CHECK_THROWS_WITH(
      tube({on, "forces.contact_line_pinning.theta_a=180"}),
      Catch::Contains("/forces/contact_line_pinning/theta_a") && Catch::Contains("(0, 180)"));
  CHECK_THROWS_WITH(tube({on, "forces.contact_line_pinning.theta_r=0"}),
                    Catch::Contains("/forces/contact_line_pinning/theta_r"));
  CHECK_THROWS_WITH(tube({on, "forces.contact_line_pinning.gamma=-1"}),
                    Catch::Contains("/forces/contact_line_pinning/gamma"));
  // Without the friction there are no lines to pin.
  auto j = read_json_file(std::string(DCA_SOURCE_DIR) + "/scenes/capillary_tube_friction.json");
  j["forces"].erase("contact_line_friction");
  j["forces"]["contact_line_pinning"] = {{"theta_r", 65}, {"theta_a", 75}};
  CHECK_THROWS_WITH(parse_scene(j), Catch::Contains("/forces/contact_line_pinning") &&
                                        Catch::Contains("contact_line_friction"));
}

TEST_CASE("ContactLines: trimmed to its foot, a line keeps the members near the meniscus",
          "[contact_line]") {
  const Scene s = tube();
  Simulation<2> sim(s);
  const double L0 = s.resolution.L0;
  ContactLineRule rule{0.85 * s.material.rho0, 1.5 * L0, 1e-3, L0};
  CellList<2> cells;
  cells.build(sim.particles(), 9 * L0, 2);
  auto lines_with = [&](double extent) {
    rule.extent = extent;
    ContactLineTracker<2> t;
    t.update(sim.particles(), cells, sim.wall_frames(), rule, 0.0);
    return t.lines();
  };
  const auto whole = lines_with(0), wide = lines_with(50 * L0), narrow = lines_with(0.5 * L0);
  REQUIRE(whole.size() == 2);
  REQUIRE(wide.size() == 2);
  REQUIRE(narrow.size() == 2);
  for (int k = 0; k < 2; ++k) {
    CHECK(wide[k].members == whole[k].members);  // a wide extent keeps every member
    CHECK(!narrow[k].members.empty());
    CHECK(narrow[k].members.size() < whole[k].members.size());
    double lo = INFINITY, hi = -INFINITY;
    for (const auto i : narrow[k].members) {
      const double sx = sim.particles().x[i].dot(narrow[k].tangent);
      lo = std::min(lo, sx), hi = std::max(hi, sx);
    }
    CHECK(hi - lo <= 1.0 * L0 + 1e-12);  // within 0.5 L0 either side of the foot
  }
}

TEST_CASE(
    "ContactLineFriction: with a slip length the split law runs where the lagged one blows up",
    "[contact_line]") {
  // zeta/eta = 30 with a Navier slip length of 4 L0, receding at 130 mm/s: the
  // law on the measured (lagged) v_cl alone drives the line's members into the
  // wall within 4 ms (physics version 2); the split law does not.
  auto run = [](double split) {
    const Scene s = load_scene(
        std::string(DCA_SOURCE_DIR) + "/scenes/capillary_tube_friction.json",
        {"zeta=1.2", "slip_length=1e-4", "speed=0.13", "direction=receding", "time.max_steps=1100",
         "threads=1", "forces.contact_line_friction.split=" + std::to_string(split)});
    Simulation<2> sim(s);
    return sim.run();
  };
  const auto lagged = run(0), split = run(1);
  CHECK(lagged.reason == Termination::penetration);
  CHECK(split.reason == Termination::step_limit);
  CHECK(split.steps == 1100);
}
