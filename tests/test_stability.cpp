// Stability guards (core/scene.hpp StabilitySpec): a run stops with a
// diagnosed reason, its record carries the diagnostics, and the hard-case
// suite's classification holds on cases whose outcome is known.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/scene_io/scene_json.hpp"
#include "core/simulation.hpp"
#include "studies/stability_suite.hpp"

using dca::core::load_scene;
using dca::core::Simulation;
using dca::core::Termination;

namespace {

dca::core::Scene droplet(std::vector<std::string> sets) {
  sets.push_back("threads=1");
  sets.push_back("time.t_max=0.002");
  return load_scene(DCA_SOURCE_DIR "/scenes/free_droplet_quick.json", sets);
}

}  // namespace

TEST_CASE("Stability: a liquid compressed beyond the bound stops as density_error", "[stability]") {
  // The lattice start compresses the quick droplet's corners by 37 % at the
  // peak (the default bound is 100 %); a bound of 5 % is crossed in its
  // first steps.
  Simulation<2> sim(droplet({"stability.max_compression=0.05"}));
  const auto r = sim.run();
  CHECK(r.reason == Termination::density_error);
  CHECK(dca::core::is_failure(r.reason));
  CHECK_THAT(r.detail, Catch::Contains("max_compression") && Catch::Contains("V_max/c"));
  CHECK(r.summary.at("max_compression") > 0.05);
  CHECK(r.steps < 100);
}

TEST_CASE("Stability: an adaptive dt falling below its bound stops as dt_collapsed",
          "[stability]") {
  // The quick droplet's dt falls from 6.2e-6 to 3.6e-6 s as the corners pull
  // in (ratio 0.58): a bound of 0.9 is crossed.
  Simulation<2> sim(droplet({"stability.min_dt_ratio=0.9"}));
  const auto r = sim.run();
  CHECK(r.reason == Termination::dt_collapsed);
  CHECK_THAT(r.detail, Catch::Contains("min_dt_ratio"));
  CHECK(r.summary.at("min_dt") < 0.9 * r.summary.at("max_dt"));
}

TEST_CASE("Stability: the default guards leave the quick droplet alone and record diagnostics",
          "[stability]") {
  Simulation<2> sim(droplet({}));
  const auto r = sim.run();
  CHECK(r.reason == Termination::time_limit);
  for (const char* k : {"max_mach", "max_compression", "min_dt", "max_dt", "mach_late_median"}) {
    INFO(k);
    REQUIRE(r.summary.count(k));
    CHECK(std::isfinite(r.summary.at(k)));
  }
  // Every sample carries this step's V_max/c and compression.
  REQUIRE(!r.samples.empty());
  CHECK(std::isfinite(r.samples.back().get("mach")));
  CHECK(std::isfinite(r.samples.back().get("compression")));
}

TEST_CASE("Stability: a substrate faster than c/10 is warned before the first step",
          "[stability]") {
  auto s = load_scene(DCA_SOURCE_DIR "/scenes/capillary_tube.json",
                      {"material.sound_speed=0.15", "threads=1"});
  Simulation<2> sim(s);
  bool warned = false;
  for (const auto& w : sim.warnings())
    warned = warned || w.find("weak compressibility") != std::string::npos;
  CHECK(warned);
}

TEST_CASE("Stability: the stability guards are scene parameters with ranges", "[stability]") {
  CHECK_THROWS_WITH(droplet({"stability.max_compression=0"}),
                    Catch::Contains("/stability/max_compression") && Catch::Contains("(0, 10]"));
  CHECK_THROWS_WITH(droplet({"stability.min_dt_ratio=2"}),
                    Catch::Contains("/stability/min_dt_ratio"));
  CHECK_THROWS_WITH(droplet({"stability.max_mach=-1"}), Catch::Contains("/stability/max_mach"));
  // The defaults leave the resolved scene (and so every run hash) as before.
  CHECK_FALSE(dca::core::scene_to_json(droplet({})).contains("stability"));
  CHECK(dca::core::scene_to_json(droplet({"stability.max_mach=0.2"})).contains("stability"));
}

TEST_CASE("Stability: the suite classifies a refused, a diagnosed and a bounded case",
          "[stability]") {
  dca::studies::HardOptions opt;
  opt.scenes_dir = DCA_SOURCE_DIR "/scenes";
  opt.only = {"droplet_fixed_dt_above_cfl", "droplet_16_particles"};
  opt.threads = 1;
  const auto out = dca::studies::run_hard_cases(opt);
  REQUIRE(out.size() == 2);
  for (const auto& o : out) {
    INFO(o.name << ": " << o.outcome << " " << o.detail);
    CHECK(o.ok);
  }
  CHECK(out[0].name == "droplet_16_particles");
  CHECK(out[0].measured == "gamma not measured (too few bulk particles)");
  CHECK(out[1].outcome == "refused");
  CHECK_THAT(out[1].detail, Catch::Contains("/time/dt"));
  opt.only = {"no_such_case"};
  CHECK_THROWS_WITH(dca::studies::run_hard_cases(opt), Catch::Contains("known: tube_advancing"));
}

TEST_CASE("Stability: every termination reads back from its stored name", "[stability]") {
  for (const Termination t : dca::core::kTerminations) {
    Termination back = Termination::steady;
    INFO(dca::core::to_string(t));
    CHECK(dca::core::termination_from_name(dca::core::to_string(t), back));
    CHECK(back == t);
    CHECK(dca::core::is_failure_name(dca::core::to_string(t)) == dca::core::is_failure(t));
  }
  Termination t{};
  CHECK_FALSE(dca::core::termination_from_name("exploded", t));
}
