// Study specs, planning and running against the store (studies/): products,
// ranges and links expand as written; the run hash ignores key order, number
// formatting and non-physical fields and follows every physical one; stored
// runs are reused; calibrations are stored and read back; a study killed with
// SIGKILL resumes and stores each run once; two processes share one store.
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <thread>
#include <tuple>

#include "core/physics_version.hpp"
#include "core/scene_io/scene_json.hpp"
#include "core/simulation.hpp"
#include "db/store.hpp"
#include "studies/planner.hpp"
#include "studies/sha256.hpp"
#include "studies/study.hpp"
#include "studies/study_runner.hpp"
#include "studies/study_spec.hpp"
#include "tests/process_helpers.hpp"
#include "tests/temp_path.hpp"

using nlohmann::json;
using namespace dca::studies;
using dca::test::TempPath;
using namespace dca::test;

namespace {

const std::string kDroplet = std::string(DCA_SOURCE_DIR) + "/scenes/free_droplet_quick.json";

// A small, short free droplet: a spec around it runs in a fraction of a second.
json small_spec(const std::string& name, double t_max = 0.002, int cells = 12) {
  return {{"name", name},
          {"scene", kDroplet},
          {"set",
           {{"time.t_max", t_max},
            {"geometry.blocks", json::array({{{"phase", "liquid"}, {"cells", {cells, cells}}}})}}}};
}

// A surface-tension calibration of three tiny droplets, alpha1 for 0.26 N/m
// (their gamma rises from about 0.24 to 0.29 N/m over these points, with a
// slope about five times its standard error, under GCC and clang alike).
json tiny_calibration() {
  json st = small_spec("st", 0.004);
  st["type"] = "surface_tension";
  st["vary"] = {{{"param", "alpha1"}, {"values", {2e-4, 5e-4, 1e-3}}}};
  st["target"] = 0.26;
  return st;
}

Plan plan_of(const json& spec, dca::db::Store* store = nullptr) {
  return plan_study(parse_study_spec(spec, "", "test spec"), store);
}

double at(const Plan& p, std::size_t k, const std::string& dotted) {
  json j = dca::core::scene_to_json(p.runs[k].scene);
  for (std::size_t s = 0, e; s <= dotted.size(); s = e + 1) {
    e = dotted.find('.', s);
    if (e == std::string::npos) e = dotted.size();
    j = j.at(dotted.substr(s, e - s));
  }
  return j.get<double>();
}

// Two short runs, then four of about half a second each (1 thread, no steady stop):
// a kill after the second lands inside the third.
json crash_spec() {
  json spec = small_spec("crash");
  spec["stop"] = {{"steady", nullptr}};
  spec["vary"] = {{{"param", "time.t_max"}, {"values", {0.002, 0.003, 0.02, 0.021, 0.022, 0.023}}}};
  return spec;
}

}  // namespace

TEST_CASE("SHA-256: the FIPS 180-4 test vectors", "[study]") {
  CHECK(sha256_hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  CHECK(sha256_hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  // Two blocks of padding (56 bytes of message).
  CHECK(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq") ==
        "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST_CASE("Planner: a product of lists and ranges, the last axis fastest", "[study]") {
  json spec = small_spec("product");
  spec["vary"] = {{{"param", "alpha1"},
                   {"range", {{"from", 1e-4}, {"to", 1e-2}, {"count", 3}, {"spacing", "log"}}}},
                  {{"param", "material.sound_speed"}, {"values", {3, 4}}}};
  const Plan p = plan_of(spec);
  REQUIRE(p.runs.size() == 6);
  const double a1[] = {1e-4, 1e-4, 1e-3, 1e-3, 1e-2, 1e-2};
  for (std::size_t k = 0; k < 6; ++k) {
    CHECK(at(p, k, "forces.pair_force.alpha1") == Approx(a1[k]).epsilon(1e-14));
    CHECK(at(p, k, "material.sound_speed") == (k % 2 ? 4 : 3));
    CHECK(p.runs[k].point["material.sound_speed"] == (k % 2 ? 4 : 3));
  }
  std::set<std::string> hashes;
  for (const auto& r : p.runs) hashes.insert(r.hash);
  CHECK(hashes.size() == 6);
  // A linear range ends exactly on its end points; values may follow a range.
  spec["vary"] = {{{"param", "alpha1"},
                   {"range", {{"from", 1e-4}, {"to", 3e-4}, {"count", 3}}},
                   {"values", {5e-4}}}};
  const Plan q = plan_of(spec);
  REQUIRE(q.runs.size() == 4);
  CHECK(at(q, 1, "forces.pair_force.alpha1") == Approx(2e-4).epsilon(1e-14));
  CHECK(at(q, 2, "forces.pair_force.alpha1") == 3e-4);
  CHECK(at(q, 3, "forces.pair_force.alpha1") == 5e-4);
}

TEST_CASE("Planner: linked parameters and multiples follow the resolved values", "[study]") {
  json spec = small_spec("linked");
  spec["vary"] = {{{"param", "eta"}, {"values", {0.013, 0.04, 0.185}}},
                  {{"param", "alpha2"}, {"values", {0.5, 0.9}}, {"times", "alpha1"}}};
  spec["linked"] = {{{"param", "eta_star"}, {"from", "eta"}, {"factor", 0.075}}};
  spec["set"]["alpha1"] = 4e-4;
  const Plan p = plan_of(spec);
  REQUIRE(p.runs.size() == 6);
  for (std::size_t k = 0; k < 6; ++k) {
    const double eta = at(p, k, "material.eta");
    CHECK(at(p, k, "forces.interfacial_viscosity.eta_star") == Approx(0.075 * eta).epsilon(1e-14));
    CHECK(at(p, k, "forces.pair_force.alpha2") ==
          Approx((k % 2 ? 0.9 : 0.5) * 4e-4).epsilon(1e-14));
  }
  CHECK(at(p, 4, "material.eta") == 0.185);
}

TEST_CASE("Planner: the hash ignores key order, number format and non-physical fields", "[study]") {
  const std::string a = R"({"name": "a", "dimension": 2,
    "material": {"rho0": 997, "sound_speed": 3.0, "eta": 0.04},
    "resolution": {"L0": 2.5e-5, "h_over_L0": 3},
    "forces": {"pressure": {}, "pair_force": {"alpha1": 5.42e-4}},
    "geometry": {"blocks": [{"phase": "liquid", "cells": [10, 10]}]},
    "time": {"t_max": 0.001}})";
  const std::string b = R"({"time": {"t_max": 1e-3}, "threads": 1,
    "geometry": {"blocks": [{"cells": [10, 10], "phase": "liquid"}]},
    "forces": {"pair_force": {"alpha1": 0.000542}, "pressure": {}},
    "resolution": {"h_over_L0": 3.0, "L0": 0.000025}, "name": "renamed",
    "description": "the same physics", "output": {"vtk": {"every": 0.01}},
    "material": {"eta": 4e-2, "sound_speed": 3, "rho0": 997.0}, "dimension": 2})";
  const auto sa = dca::core::parse_scene(json::parse(a));
  const auto sb = dca::core::parse_scene(json::parse(b));
  CHECK(run_hash(sa) == run_hash(sb));
  // Any physical change moves it.
  for (const char* o :
       {"material.sound_speed=3.0000001", "time.t_max=0.002", "forces.pair_force.alpha1=5.43e-4",
        "numerics.pair_precision=\"float\"", "geometry.jitter=0.01"}) {
    json j = json::parse(a);
    dca::core::apply_override(j, o);
    CHECK(run_hash(dca::core::parse_scene(j)) != run_hash(sa));
  }
  CHECK(run_hash(sa).size() == 64);
  // A block by size is the block of cells it resolves to.
  json sized = json::parse(a);
  sized["geometry"]["blocks"][0].erase("cells");
  sized["geometry"]["blocks"][0]["size"] = {2.5e-4, 2.5e-4};
  CHECK(run_hash(dca::core::parse_scene(sized)) == run_hash(sa));
  dca::core::apply_override(sized, "resolution.L0=1.25e-5");
  CHECK(run_hash(dca::core::parse_scene(sized)) != run_hash(sa));
}

TEST_CASE("Study spec: bad input names the JSON path and the allowed values", "[study]") {
  auto err = [](json spec) {
    try {
      plan_of(spec);
    } catch (const SpecError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  json s = small_spec("bad");
  s["vary"] = {{{"parm", "alpha1"}, {"values", {1e-4}}}};
  CHECK_THAT(err(s), Catch::Contains("/vary/0/parm") && Catch::Contains("did you mean 'param'"));
  s["vary"] = {{{"param", "alpha1"},
                {"range", {{"from", 0}, {"to", 1e-3}, {"count", 3}, {"spacing", "log"}}}}};
  CHECK_THAT(err(s), Catch::Contains("/vary/0/range") && Catch::Contains("from > 0"));
  s["vary"] = {{{"param", "alpha1"}, {"range", {{"from", 1e-4}, {"to", 1e-3}, {"count", 2.5}}}}};
  CHECK_THAT(err(s), Catch::Contains("/vary/0/range/count"));
  s["vary"] = {{{"param", "alpha1"}, {"values", {1e-4, 1e-4}}}};
  CHECK_THAT(err(s), Catch::Contains("runs 1 and 2 are the same scene"));
  s["vary"] = {{{"param", "material.sound_speed"}, {"values", {3, -1}}}};
  CHECK_THAT(err(s), Catch::Contains("run 2") && Catch::Contains("/material/sound_speed"));
  s["vary"] = json::array();
  s["repeats"] = 3;
  CHECK_THAT(err(s), Catch::Contains("/repeats") && Catch::Contains("geometry.jitter"));
  s.erase("repeats");
  s["use_calibrations"] = {"alpha1"};
  CHECK_THAT(err(s), Catch::Contains("/use_calibrations") && Catch::Contains("store"));
  s.erase("use_calibrations");
  s["type"] = "surface_tension";
  CHECK_THAT(err(s), Catch::Contains("/vary") && Catch::Contains("forces.pair_force.alpha1"));
  s["type"] = "sweeps";
  CHECK_THAT(err(s), Catch::Contains("/type") && Catch::Contains("allowed sweep"));
  s.erase("type");
  s["scene"] = "/nonexistent/scene.json";
  CHECK_THAT(err(s), Catch::Contains("/scene") && Catch::Contains("cannot open"));
  CHECK_THROWS_WITH(load_study_spec("/nonexistent/spec.json"), Catch::Contains("cannot open"));
}

TEST_CASE("Study: repeats differ only through the jitter seed", "[study]") {
  json spec = small_spec("repeats");
  spec["set"]["geometry.jitter"] = 0.05;
  spec["repeats"] = 3;
  const Plan p = plan_of(spec);
  REQUIRE(p.runs.size() == 3);
  CHECK(p.runs[0].hash != p.runs[1].hash);
  CHECK(p.runs[2].point["repeat"] == 2);
  dca::core::Simulation<2> s0(p.runs[0].scene), s0b(p.runs[0].scene), s1(p.runs[1].scene);
  CHECK(s0.particles().x[5] == s0b.particles().x[5]);
  CHECK(s0.particles().x[5] != s1.particles().x[5]);
  // Every liquid particle is within 0.05 L0 of its lattice site (block origin 0;
  // the engine sorts particles, so compare with the nearest site), and moved.
  const double L0 = p.runs[0].scene.resolution.L0;
  double largest = 0;
  for (const auto& x : s1.particles().x)
    for (int d = 0; d < 2; ++d) {
      const double r = x[d] / L0 - 0.5;
      const double off = std::abs(r - std::round(r));
      CHECK(off <= 0.05 + 1e-9);
      largest = std::max(largest, off);
    }
  CHECK(largest > 0.04);
}

TEST_CASE("Study: stored runs are reused, and a scene the engine refuses is stored as failed",
          "[study]") {
  TempPath t;
  dca::db::Store store(t.str());
  json spec = small_spec("reuse");
  spec["vary"] = {{{"param", "alpha1"}, {"values", {2e-4, 4e-4}}}};
  RunOptions opt;
  opt.jobs = 2;
  opt.threads = 1;
  const auto r1 = run_plan(plan_of(spec, &store), store, opt);
  CHECK(r1.planned == 2);
  CHECK(r1.ran == 2);
  CHECK(r1.reused == 0);
  CHECK(store.run_count() == 2);
  CHECK(scalar(store, "SELECT count(*) FROM samples") > 0);
  spec["vary"][0]["values"] = {2e-4, 4e-4, 5e-4};
  const auto r2 = run_plan(plan_of(spec, &store), store, opt);
  CHECK(r2.reused == 2);
  CHECK(r2.ran == 1);
  CHECK(r2.outcomes[0].result.summary.at("gamma") == r1.outcomes[0].result.summary.at("gamma"));
  // Two study rows (the spec changed), three runs, five links.
  CHECK(store.studies().size() == 2);
  CHECK(store.run_count() == 3);
  CHECK(scalar(store, "SELECT count(*) FROM study_runs") == 5);

  json bad = small_spec("throws");
  bad["set"]["time.dt"] = 1e-3;  // above the CFL limit: the engine refuses it
  bad["vary"] = {{{"param", "alpha1"}, {"values", {2e-4}}}};
  const auto r3 = run_plan(plan_of(bad, &store), store, opt);
  CHECK(r3.failed == 1);
  CHECK_THAT(r3.outcomes[0].error, Catch::Contains("/time/dt"));
  // Refused by the engine: stored as a failed run with its reason, and reused
  // (not retried) by a rerun.
  REQUIRE(r3.outcomes[0].run_id > 0);
  CHECK(store.run_count() == 4);
  const auto rec = store.run(r3.outcomes[0].run_id);
  REQUIRE(rec);
  CHECK(rec->termination == "refused");
  CHECK_THAT(rec->detail, Catch::Contains("exceeds the CFL limit"));
  const auto r4 = run_plan(plan_of(bad, &store), store, opt);
  CHECK(r4.reused == 1);
  CHECK(r4.ran == 0);
  CHECK(r4.outcomes[0].result.reason == dca::core::Termination::refused);
  CHECK(store.run_count() == 4);
}

TEST_CASE("Study: calibrations are stored with their runs and read by later studies", "[study]") {
  TempPath t;
  dca::db::Store store(t.str());
  const auto rep = run_plan(plan_of(tiny_calibration(), &store), store);
  INFO(rep.calibration_error);
  REQUIRE(rep.calibration_id > 0);
  const auto cal = store.latest_calibration("surface_tension");
  REQUIRE(cal);
  CHECK(cal->run_ids.size() == 3);
  const json r = json::parse(cal->result_json);
  REQUIRE(r["alpha1_for_target"].is_number());
  CHECK(r["points"].size() == 3);

  json sweep = small_spec("uses");
  sweep["use_calibrations"] = {"alpha1"};
  const Plan p = plan_of(sweep, &store);
  const double want = r["alpha1_for_target_interp"].is_number()
                          ? r["alpha1_for_target_interp"].get<double>()
                          : r["alpha1_for_target"].get<double>();
  CHECK(at(p, 0, "forces.pair_force.alpha1") == want);
  CHECK(p.calibrations["alpha1"]["calibration_id"] == cal->id);
  // gamma is for a tube probe's Ca; a droplet scene has none.
  sweep["use_calibrations"] = {"gamma"};
  CHECK_THROWS_WITH(plan_of(sweep, &store), Catch::Contains("tube probe"));
}

TEST_CASE("Study: alpha2@sessile and alpha2@tube pick the calibration of that geometry",
          "[study]") {
  TempPath t;
  dca::db::Store store(t.str());
  auto store_ca = [&](json r) {
    dca::db::ResultRecord ca;
    ca.kind = "contact_angle";
    r["target_theta"] = 65;
    ca.result_json = r.dump();
    return store.store_calibration(ca);
  };
  // One from before there was a geometry (a sessile drop), a tube one, a newer sessile one.
  const auto old_sessile = store_ca({{"alpha2_for_target", 2.7e-4}});
  const auto tube = store_ca({{"alpha2_for_target", 3.1e-4}, {"geometry", "tube"}});
  json sweep = small_spec("uses");
  sweep["use_calibrations"] = {"alpha2@sessile"};
  CHECK(plan_of(sweep, &store).calibrations["alpha2"]["calibration_id"] == old_sessile);
  sweep["use_calibrations"] = {"alpha2@tube"};
  Plan p = plan_of(sweep, &store);
  CHECK(p.calibrations["alpha2"]["calibration_id"] == tube);
  CHECK(p.calibrations["alpha2"]["geometry"] == "tube");
  CHECK(at(p, 0, "forces.pair_force.alpha2") == 3.1e-4);
  const auto new_sessile = store_ca({{"alpha2_for_target", 2.9e-4}, {"geometry", "sessile"}});
  sweep["use_calibrations"] = {"alpha2"};  // the latest, whatever its geometry
  CHECK(plan_of(sweep, &store).calibrations["alpha2"]["calibration_id"] == new_sessile);
  sweep["use_calibrations"] = {"alpha2@tube"};
  CHECK(plan_of(sweep, &store).calibrations["alpha2"]["calibration_id"] == tube);
  sweep["use_calibrations"] = {"alpha2@drop"};
  CHECK_THROWS_WITH(plan_of(sweep, &store), Catch::Contains("alpha2@tube"));
}

TEST_CASE("Study: a calibration whose measured value does not follow the parameter is refused",
          "[study]") {
  // Over alpha1 = 1e-4 .. 5e-4 the tiny droplets' gamma stays at 0.24-0.25
  // N/m: the line's slope is far below its standard error, and its inverse
  // (anything from -0.7 to 0.4 J for a target of 0.05 N/m, depending on the
  // compiler) was once stored as a calibration.
  TempPath t;
  dca::db::Store store(t.str());
  json st = tiny_calibration();
  st["vary"][0]["values"] = {1e-4, 3e-4, 5e-4};
  st["target"] = 0.05;
  const auto rep = run_plan(plan_of(st, &store), store);
  CHECK(rep.ran == 3);
  CHECK(rep.calibration_id == 0);
  CHECK_THAT(rep.calibration_error, Catch::Contains("gamma does not rise with alpha1") &&
                                        Catch::Contains("wider alpha1 range"));
  CHECK_FALSE(store.latest_calibration("surface_tension"));
  // Every point's run is still stored (a wider sweep reuses them).
  CHECK(store.run_count() == 3);
}

TEST_CASE("Parallelism: small runs one per core, large runs one at a time with all threads",
          "[study]") {
  auto p = choose_parallelism(10, 2, 0, 0, 500);
  CHECK(p.jobs == 2);
  CHECK(p.threads == 1);
  p = choose_parallelism(10, 2, 0, 0, 7136);
  CHECK(p.jobs == 1);
  CHECK(p.threads == 2);
  p = choose_parallelism(1, 2, 0, 0, 500);
  CHECK(p.jobs == 1);
  CHECK(p.threads == 2);
  p = choose_parallelism(10, 8, 0, 2, 7136);
  CHECK(p.jobs == 4);
  p = choose_parallelism(10, 2, 2, 0, 7136);
  CHECK(p.jobs == 2);
  CHECK(p.threads == 1);
  CHECK(choose_parallelism(0, 2, 0, 0, 0).how.find("nothing to run") != std::string::npos);
}

TEST_CASE("Study: a study killed with SIGKILL keeps every stored run whole and resumes",
          "[study][crash]") {
  TempPath db, spec_file(".json");
  const json spec = crash_spec();
  write_file(spec_file.str(), spec.dump());
  const pid_t pid = spawn(
      {DCA_EXE, "study", spec_file.str(), "--db", db.str(), "--jobs", "1", "--threads", "1", "-q"});
  REQUIRE(pid > 0);
  // Kill it once two runs are stored, while the third (about half a second) is in flight.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (stored_runs(db.str()) < 2 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  kill(pid, SIGKILL);
  CHECK(wait_exit(pid) == -SIGKILL);
  dca::db::Store store(db.str());
  CHECK(integrity(store) == "ok");
  const std::int64_t before = store.run_count();
  INFO("runs stored when killed: " << before);
  REQUIRE(before >= 2);
  REQUIRE(before < 6);  // killed mid-way, not after the end
  CHECK(scalar(store, "SELECT count(*) FROM samples WHERE run_id NOT IN (SELECT id FROM runs)") ==
        0);
  const auto rep = run_plan(plan_of(spec, &store), store);
  CHECK(rep.reused == static_cast<std::size_t>(before));
  CHECK(rep.ran == 6 - static_cast<std::size_t>(before));
  CHECK(store.run_count() == 6);
  CHECK(scalar(store, "SELECT count(DISTINCT hash) FROM runs") == 6);
  // Every run is whole: as many samples as a fresh run of the same scene gives
  // (the engine is deterministic), numbered from 0.
  const Plan p = plan_of(spec, &store);
  for (const auto& r : p.runs) {
    const auto rec = store.find_run(r.hash);
    REQUIRE(rec);
    dca::core::Simulation<2> sim(r.scene);
    const auto fresh = sim.run();
    const auto id = std::to_string(rec->id);
    CHECK(scalar(store, "SELECT count(*) FROM samples WHERE run_id = " + id) ==
          static_cast<std::int64_t>(fresh.samples.size()));
    CHECK(scalar(store, "SELECT max(seq) FROM samples WHERE run_id = " + id) ==
          static_cast<std::int64_t>(fresh.samples.size()) - 1);
  }
}

namespace {

// Each stored run's summary by hash: what two stores are compared by.
std::map<std::string, std::string> summaries(dca::db::Store& store) {
  std::map<std::string, std::string> out;
  dca::db::Statement st(store.database(), "SELECT hash, summary_json FROM runs");
  while (st.step()) out[st.column_text(0)] = st.column_text(1);
  return out;
}

// crash_spec with a third run of about 2 s (t_max 0.02 took 0.2 s): in
// flight when the test signals, 0.2 s after the second run is stored.
json interrupt_spec() {
  json spec = crash_spec();
  spec["vary"][0]["values"][2] = 0.2;
  return spec;
}

// dca study on a spec, stopped by `sig` (twice for `twice`) once `after` runs
// are stored; its exit status and output.
struct Stopped {
  int rc;
  std::string log;
};
Stopped stop_study(const TempPath& db, const std::string& spec, int sig, std::int64_t after,
                   const std::string& grace, bool twice = false) {
  TempPath log(".log");
  const pid_t pid = spawn_logged({DCA_EXE, "study", spec, "--db", db.str(), "--jobs", "1",
                                  "--threads", "1", "--grace", grace, "-q"},
                                 log.str());
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (stored_runs(db.str()) < after && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  // The next run has started (and, at about 2 s, is still in flight).
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  kill(pid, sig);
  if (twice) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    kill(pid, sig);
  }
  const int rc = wait_exit(pid);
  return {rc, read_text(log.str())};
}

}  // namespace

TEST_CASE("Study: SIGINT and SIGTERM stop a study: 130 / 143, a resume hint, nothing half-stored",
          "[study][crash]") {
  TempPath spec_file(".json"), ref_db;
  const json spec = interrupt_spec();
  write_file(spec_file.str(), spec.dump());
  dca::db::Store ref(ref_db.str());
  run_plan(plan_of(spec, &ref), ref);
  const auto want = summaries(ref);
  REQUIRE(want.size() == 6);
  for (const auto& [sig, code, grace] :
       {std::tuple{SIGINT, 130, "30"}, std::tuple{SIGTERM, 143, "0"}}) {
    TempPath db;
    const auto s = stop_study(db, spec_file.str(), sig, 2, grace);
    INFO(s.log);
    CHECK(s.rc == code);
    CHECK(s.log.find("dca: stopping: no new runs") != std::string::npos);
    CHECK(s.log.find(sig == SIGINT ? "interrupted by SIGINT" : "interrupted by SIGTERM") !=
          std::string::npos);
    CHECK(s.log.find("Resume (stored runs are reused):\n  dca study " + spec_file.str() + " --db " +
                     db.str()) != std::string::npos);
    dca::db::Store store(db.str());
    CHECK(integrity(store) == "ok");
    const std::int64_t before = store.run_count();
    CHECK(before >= 2);
    CHECK(before < 6);
    // The 2 s run in flight: with --grace 30 it ends and is stored, with
    // --grace 0 it is abandoned (not stored) and runs on resume.
    CHECK(s.log.find(sig == SIGINT ? "0 abandoned in flight" : "1 abandoned in flight") !=
          std::string::npos);
    if (sig == SIGINT) CHECK(before == 3);
    CHECK(scalar(store, "SELECT count(*) FROM samples WHERE run_id NOT IN (SELECT id FROM runs)") ==
          0);
    const auto rep = run_plan(plan_of(spec, &store), store);
    CHECK(rep.reused == static_cast<std::size_t>(before));
    CHECK(rep.ran == 6 - static_cast<std::size_t>(before));
    CHECK(summaries(store) == want);  // as an uninterrupted study stored them
  }
}

TEST_CASE("Study: a second SIGINT ends the study at once and leaves the store whole",
          "[study][crash]") {
  TempPath spec_file(".json"), db;
  const json spec = interrupt_spec();
  write_file(spec_file.str(), spec.dump());
  const auto s = stop_study(db, spec_file.str(), SIGINT, 2, "1000", true);
  INFO(s.log);
  CHECK(s.rc == -SIGINT);
  dca::db::Store store(db.str());
  CHECK(integrity(store) == "ok");
  CHECK(store.run_count() < 6);
  CHECK(scalar(store, "SELECT count(*) FROM samples WHERE run_id NOT IN (SELECT id FROM runs)") ==
        0);
  const auto rep = run_plan(plan_of(spec, &store), store);
  CHECK(rep.reused + rep.ran == 6);
}

TEST_CASE("Study: runs an older physics version stored are run again, never reused", "[study]") {
  TempPath db;
  json spec = small_spec("older_physics");
  spec["vary"] = {{{"param", "alpha1"}, {"values", {2e-4, 3e-4}}}};
  dca::db::Store store(db.str());
  const Plan plan = plan_of(spec, &store);
  REQUIRE(run_plan(plan, store).ran == 2);
  // The same runs as the previous physics version would have stored them:
  // its hash ("dca physics N-1\n" + the canonical scene) and its number.
  const int older = dca::core::kPhysicsVersion - 1;
  for (const auto& r : plan.runs) {
    dca::db::Statement st(store.database(),
                          "UPDATE runs SET hash = ?1, physics_version = ?2 WHERE hash = ?3");
    st.bind(1, sha256_hex("dca physics " + std::to_string(older) + "\n" +
                          canonical_scene(r.scene).dump()));
    st.bind(2, older);
    st.bind(3, r.hash);
    st.step();
  }
  const auto rep = run_plan(plan_of(spec, &store), store);
  CHECK(rep.reused == 0);
  CHECK(rep.ran == 2);
  CHECK(store.run_count() == 4);  // the older runs stay, apart
  CHECK(scalar(store, "SELECT count(*) FROM runs WHERE physics_version = " +
                          std::to_string(dca::core::kPhysicsVersion)) == 2);
  for (const auto& o : rep.outcomes) CHECK(o.status == RunStatus::ran);
}

TEST_CASE("Study: a store that cannot grow stops the study, names the store, keeps every run",
          "[study][crash]") {
  TempPath spec_file(".json"), ref_db, empty_db, db, log(".log");
  const json spec = crash_spec();
  write_file(spec_file.str(), spec.dump());
  dca::db::Store ref(ref_db.str());
  run_plan(plan_of(spec, &ref), ref);
  const auto want = summaries(ref);
  // Room for about half the runs: SQLite then answers SQLITE_FULL, as a full disk does.
  const std::int64_t full = scalar(ref, "PRAGMA page_count");
  std::int64_t empty = 0;
  {
    dca::db::Store e(empty_db.str());
    empty = scalar(e, "PRAGMA page_count");
  }
  const std::string pages = std::to_string(empty + (full - empty) / 2);
  INFO("pages: empty " << empty << ", 6 runs " << full << ", allowed " << pages);
  const pid_t pid = spawn_logged(
      {DCA_EXE, "study", spec_file.str(), "--db", db.str(), "--jobs", "1", "--threads", "1", "-q"},
      log.str(), "DCA_FAULT_STORE_MAX_PAGES", pages.c_str());
  CHECK(wait_exit(pid) == 1);
  const std::string out = read_text(log.str());
  INFO(out);
  CHECK(out.find("dca: error: database '" + db.str() + "'") != std::string::npos);
  CHECK(out.find("database or disk is full (the store cannot grow") != std::string::npos);
  dca::db::Store store(db.str());
  CHECK(integrity(store) == "ok");
  const std::int64_t before = store.run_count();
  CHECK(before >= 1);
  CHECK(before < 6);
  CHECK(scalar(store, "SELECT count(*) FROM samples WHERE run_id NOT IN (SELECT id FROM runs)") ==
        0);
  // What was stored is whole: each run's samples as in the reference store.
  for (const auto& [hash, summary] : summaries(store)) {
    CHECK(want.at(hash) == summary);
    const std::string q =
        "SELECT count(*) FROM samples s JOIN runs r ON r.id = s.run_id WHERE "
        "r.hash = '" +
        hash + "'";
    CHECK(scalar(store, q) == scalar(ref, q));
  }
  const auto rep = run_plan(plan_of(spec, &store), store);
  CHECK(rep.reused == static_cast<std::size_t>(before));
  CHECK(summaries(store) == want);
}

TEST_CASE("Study: a process killed inside a run's transaction leaves no trace of that run",
          "[study][crash]") {
  TempPath db, spec_file(".json");
  json spec = small_spec("commit");
  spec["vary"] = {{{"param", "alpha1"}, {"values", {2e-4, 3e-4, 4e-4}}}};
  write_file(spec_file.str(), spec.dump());
  // Killed with run 2 and all its samples written but not committed.
  const pid_t pid = spawn(
      {DCA_EXE, "study", spec_file.str(), "--db", db.str(), "--jobs", "1", "--threads", "1", "-q"},
      "DCA_FAULT_KILL_BEFORE_COMMIT", "2");
  CHECK(wait_exit(pid) == -SIGKILL);
  dca::db::Store store(db.str());
  CHECK(integrity(store) == "ok");
  CHECK(store.run_count() == 1);
  CHECK(scalar(store, "SELECT count(*) FROM samples WHERE run_id NOT IN (SELECT id FROM runs)") ==
        0);
  CHECK(scalar(store, "SELECT count(*) FROM study_runs") == 1);
  const Plan p = plan_of(spec, &store);
  CHECK(store.find_run(p.runs[0].hash));
  CHECK_FALSE(store.find_run(p.runs[1].hash));
  const auto rep = run_plan(p, store);
  CHECK(rep.reused == 1);
  CHECK(rep.ran == 2);
  CHECK(store.run_count() == 3);
}

TEST_CASE("Study: two processes on one store do not corrupt it", "[study][crash]") {
  TempPath db, spec_file(".json");
  json spec = small_spec("shared", 0.01, 16);
  spec["vary"] = {{{"param", "alpha1"}, {"range", {{"from", 2e-4}, {"to", 5e-4}, {"count", 4}}}}};
  write_file(spec_file.str(), spec.dump());
  const std::vector<std::string> args{DCA_EXE,  "study", spec_file.str(), "--db", db.str(),
                                      "--jobs", "1",     "--threads",     "1",    "-q",
                                      "--json"};
  const pid_t a = spawn(args), b = spawn(args);
  CHECK(wait_exit(a) == 0);
  CHECK(wait_exit(b) == 0);
  dca::db::Store store(db.str());
  CHECK(integrity(store) == "ok");
  CHECK(store.run_count() == 4);
  CHECK(scalar(store, "SELECT count(*) FROM study_runs") == 4);
  CHECK(store.studies().size() == 1);
}

TEST_CASE("Presets: every preset parses and plans the runs its file describes", "[study]") {
  TempPath t;
  dca::db::Store store(t.str());
  // Calibrations as the quick suite's first steps store them (alpha1 inside the
  // calibrated points, so gamma interpolates).
  dca::db::ResultRecord st;
  st.kind = "surface_tension";
  st.result_json =
      json({{"target_gamma", 0.28},
            {"alpha1_for_target", 5.3e-4},
            {"alpha1_for_target_interp", 5.3e-4},
            {"points",
             {{{"alpha1", 4.6e-4}, {"gamma", 0.257}}, {{"alpha1", 5.5e-4}, {"gamma", 0.285}}}}})
          .dump();
  store.store_calibration(st);
  dca::db::ResultRecord ca;
  ca.kind = "contact_angle";
  ca.result_json = json({{"target_theta", 65}, {"alpha2_for_target", 2.7e-4}}).dump();
  store.store_calibration(ca);
  const std::string dir = std::string(DCA_SOURCE_DIR) + "/studies/presets/";
  const std::vector<std::pair<std::string, std::size_t>> want{{"surface_tension", 7},
                                                              {"surface_tension_quick", 7},
                                                              {"contact_angle", 6},
                                                              {"contact_angle_quick", 6},
                                                              {"fig6", 60},
                                                              {"fig6_quick", 12},
                                                              {"fig6_fast", 28},
                                                              {"fig6_laminar_quick", 12},
                                                              {"fig8_12", 72},
                                                              {"fig8_12_quick", 12},
                                                              {"fig8_12_fast", 24},
                                                              {"fig13", 48},
                                                              {"fig13_quick", 3},
                                                              {"fig13_fast", 9},
                                                              {"fig13_laminar", 48},
                                                              {"fig13_laminar_quick", 3},
                                                              {"fig13_laminar_fast", 9},
                                                              {"quasi_static", 2},
                                                              {"quasi_static_quick", 2},
                                                              {"quick_sweep", 4},
                                                              {"resolution_slip", 12},
                                                              {"tube_slip", 32},
                                                              {"tube_friction", 12},
                                                              {"tube_friction_sweep", 24},
                                                              {"tube_pinning", 4},
                                                              {"tube_friction_fig6", 6},
                                                              {"tube_friction_selftest", 6},
                                                              {"tube_friction_fig8_12", 30},
                                                              {"tube_friction_slip_grid", 30},
                                                              {"tube_friction_selftest_grid", 10},
                                                              {"tube_friction_balance", 60},
                                                              {"tube_friction_selftest_seeds", 15},
                                                              {"spreading_friction", 3},
                                                              {"resolution_tube_friction_25um", 3},
                                                              {"resolution_tube_friction_50um", 3},
                                                              {"resolution_tube", 4},
                                                              {"resolution_sessile", 3}};
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".json") ++files;
  CHECK(files == want.size() + 3);  // + the suites quick.json, levers_quick.json and paper.json
  for (const auto& [name, runs] : want) {
    INFO(name);
    const StudySpec spec = load_study_spec(dir + name + ".json");
    CHECK(spec.name == name);
    CHECK_FALSE(spec.cost.empty());
    CHECK_FALSE(spec.description.empty());
    CHECK(plan_study(spec, &store).runs.size() == runs);
  }
  // The suites, step by step (each step is read and checked with the suite).
  const std::vector<std::pair<std::string, std::vector<std::string>>> suites{
      {"quick", {"surface_tension_quick", "contact_angle_quick", "quick_sweep"}},
      {"paper",
       {"surface_tension", "contact_angle", "fig6_fast", "fig8_12_fast", "fig13_fast",
        "fig13_laminar_fast"}}};
  for (const auto& [name, steps] : suites) {
    INFO(name);
    std::ifstream in(dir + name + ".json");
    const auto raw = nlohmann::json::parse(in);
    REQUIRE(is_suite(raw));
    const Suite suite = parse_suite(raw, dir + name + ".json");
    REQUIRE(suite.steps.size() == steps.size());
    for (std::size_t k = 0; k < steps.size(); ++k) CHECK(suite.steps[k].name == steps[k]);
  }
  // The speed-against-error levers (studies/presets/levers/), one study each.
  const std::vector<std::pair<std::string, std::size_t>> levers{
      {"drop_cutoff", 3},    {"drop_time_step", 3},       {"drop_precision", 2},
      {"drop_cells", 2},     {"drop_resolution_50um", 1}, {"drop_resolution_25um", 1},
      {"tube_precision", 2}, {"tube_mass_scaling", 2},    {"tube_steady_stop", 3}};
  std::size_t lever_files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir + "levers"))
    if (e.path().extension() == ".json") ++lever_files;
  CHECK(lever_files == levers.size());
  for (const auto& [file, runs] : levers) {
    INFO(file);
    const StudySpec spec = load_study_spec(dir + "levers/" + file + ".json");
    CHECK(spec.name.rfind("levers_", 0) == 0);
    CHECK_FALSE(spec.cost.empty());
    CHECK(plan_study(spec, &store).runs.size() == runs);
  }
  const Plan fig6 = plan_study(load_study_spec(dir + "fig6.json"), &store);
  CHECK(at(fig6, 0, "substrate.speed") == Approx(2e-6).epsilon(1e-12));
  CHECK(at(fig6, 22, "substrate.speed") == 0.02);
  CHECK(at(fig6, 28, "substrate.speed") == 0.15);
  const Plan fig13 = plan_study(load_study_spec(dir + "fig13.json"), &store);
  for (std::size_t k = 0; k < fig13.runs.size(); ++k)
    CHECK(at(fig13, k, "forces.interfacial_viscosity.eta_star") ==
          Approx(0.075 * at(fig13, k, "material.eta")).epsilon(1e-14));
}

TEST_CASE("Study: a calibration is used only at its own resolution, kernel and pair law",
          "[study]") {
  TempPath t;
  dca::db::Store store(t.str());
  REQUIRE(run_plan(plan_of(tiny_calibration(), &store), store).calibration_id > 0);
  json sweep = small_spec("coarser");
  sweep["use_calibrations"] = {"alpha1"};
  CHECK_NOTHROW(plan_of(sweep, &store));
  sweep["set"]["resolution.L0"] = 5e-5;
  CHECK_THROWS_WITH(plan_of(sweep, &store),
                    Catch::Contains("calibrate at this resolution") && Catch::Contains("5e-05"));
}

TEST_CASE("Store: read-only opening refuses a file that is not a current dca store",
          "[db][store]") {
  TempPath t;
  { dca::db::Database db(t.str()); }
  CHECK_THROWS_WITH(dca::db::Store::read_only(t.str()), Catch::Contains("schema version 0"));
  { dca::db::Store s(t.str()); }
  CHECK(dca::db::Store::read_only(t.str()).run_count() == 0);
}
