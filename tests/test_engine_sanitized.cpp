// The engine's code paths, briefly, for the CI's ASan + UBSan build
// (dca_sanitizer_engine_tests, ctest label sanitizer_ci): every shipped scene
// for a few dozen steps, each probe's scene on two threads and in float pair
// loops, the force models no shipped scene enables, and a study through the
// runner and the store with two runs at a time. What these tests assert
// is little (the runs end without a failure); what they are for is that the
// sanitizers watch the pair loops, every force and probe and the study
// runner, the code that runs longest, on every CI run.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "core/scene_io/scene_json.hpp"
#include "core/simulation.hpp"
#include "db/store.hpp"
#include "studies/planner.hpp"
#include "studies/study_runner.hpp"
#include "studies/study_spec.hpp"
#include "tests/temp_path.hpp"

namespace fs = std::filesystem;

namespace {

std::vector<std::string> scene_files() {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(fs::path(DCA_SOURCE_DIR) / "scenes"))
    if (e.path().extension() == ".json") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

// A scene for `steps` steps: the probe samples (and its summary runs) when
// its cadence is at most a third of that.
dca::core::RunResult run_briefly(const std::string& file, std::vector<std::string> sets,
                                 unsigned threads, long steps = 40) {
  sets.push_back("time.max_steps=" + std::to_string(steps));
  dca::core::Scene scene = dca::core::load_scene(file, sets);
  scene.threads = threads;
  dca::core::Simulation<2> sim(scene);
  return sim.run();
}

}  // namespace

TEST_CASE("Sanitized engine: every shipped scene on one thread", "[sanitizer]") {
  for (const auto& file : scene_files()) {
    INFO(file);
    const auto r = run_briefly(file, {}, 1);
    CHECK_FALSE(dca::core::is_failure(r.reason));
    CHECK(r.steps > 0);
  }
}

TEST_CASE("Sanitized engine: two threads and float pair loops on each probe's scene",
          "[sanitizer]") {
  const std::string scenes = std::string(DCA_SOURCE_DIR) + "/scenes/";
  for (const char* scene :
       {"free_droplet_quick.json", "sessile_droplet_quick.json", "capillary_tube.json",
        "capillary_tube_friction.json", "slip_couette_coarse.json"}) {
    for (const auto& [precision, threads] : {std::pair{"double", 2u}, std::pair{"float", 1u}}) {
      INFO(scene << ", " << precision << ", " << threads << " thread(s)");
      const auto r = run_briefly(scenes + scene,
                                 {std::string("numerics.pair_precision=") + precision}, threads);
      CHECK_FALSE(dca::core::is_failure(r.reason));
      CHECK(r.steps > 0);
    }
  }
}

TEST_CASE("Sanitized engine: the forces and laws no shipped scene enables", "[sanitizer]") {
  const std::string scenes = std::string(DCA_SOURCE_DIR) + "/scenes/";
  struct Case {
    std::string scene;
    std::vector<std::string> sets;
  };
  const std::vector<Case> cases = {
      {"capillary_tube_friction.json",
       {"forces.contact_line_pinning.theta_r=60", "forces.contact_line_pinning.theta_a=75",
        "forces.contact_line_pinning.gamma=0.259", "substrate.settle=0", "substrate.ramp=0"}},
      {"free_droplet_quick.json", {"forces.pair_force.law=\"paper_potential\""}},
      {"free_droplet_quick.json", {"forces.pair_force.law=\"liu_meakin_huang\""}},
      {"sessile_droplet_quick.json", {"forces.pair_force.law=\"liu_meakin_huang\""}},
  };
  for (const auto& c : cases) {
    INFO(c.scene);
    for (const auto& s : c.sets) INFO(s);
    const auto r = run_briefly(scenes + c.scene, c.sets, 2);
    CHECK(r.steps > 0);
  }
}

TEST_CASE("Sanitized engine: a study through the runner and the store, two runs at a time",
          "[sanitizer]") {
  dca::test::TempPath db;
  const nlohmann::json spec = {
      {"name", "sanitized"},
      {"scene", std::string(DCA_SOURCE_DIR) + "/scenes/free_droplet_quick.json"},
      {"set",
       {{"time.t_max", 0.002}, {"geometry.blocks", {{{"phase", "liquid"}, {"cells", {12, 12}}}}}}},
      {"vary", {{{"param", "alpha1"}, {"values", {2e-4, 3e-4, 4e-4, 5e-4}}}}}};
  dca::db::Store store(db.str());
  const auto spec_v = dca::studies::parse_study_spec(spec, ".");
  const auto plan = dca::studies::plan_study(spec_v, &store);
  dca::studies::RunOptions opt;
  opt.jobs = 2;
  opt.threads = 1;
  const auto rep = dca::studies::run_plan(plan, store, opt);
  CHECK(rep.ran == 4);
  CHECK(store.run_count() == 4);
  const auto again = dca::studies::run_plan(dca::studies::plan_study(spec_v, &store), store, opt);
  CHECK(again.reused == 4);
}
