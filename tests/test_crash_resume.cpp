// Crash safety end to end (issue 9, part 6): `dca study` killed with SIGKILL
// at random moments and resumed with the same command each time stores every
// run exactly once, and the store then holds bit-for-bit the results of an
// uninterrupted study (same inputs, same thread count).
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <thread>

#include "tests/process_helpers.hpp"
#include "tests/temp_path.hpp"

using nlohmann::json;
using namespace dca::test;

TEST_CASE("Study: killed at random moments and resumed each time, it equals an uninterrupted study",
          "[study][crash]") {
  // Two short runs and four of about a second each, one at a time on 1 thread.
  json spec = {
      {"name", "random_kills"},
      {"scene", std::string(DCA_SOURCE_DIR) + "/scenes/free_droplet_quick.json"},
      {"set", {{"geometry.blocks", json::array({{{"phase", "liquid"}, {"cells", {12, 12}}}})}}},
      {"stop", {{"steady", nullptr}}},
      {"vary", {{{"param", "time.t_max"}, {"values", {0.002, 0.003, 0.05, 0.051, 0.052, 0.053}}}}}};
  TempPath ref_db, db, spec_file(".json");
  write_file(spec_file.str(), spec.dump());
  auto command = [&](const TempPath& store) {
    return std::vector<std::string>{DCA_EXE,  "study", spec_file.str(), "--db", store.str(),
                                    "--jobs", "1",     "--threads",     "1",    "-q"};
  };
  const auto t0 = std::chrono::steady_clock::now();
  REQUIRE(wait_exit(spawn(command(ref_db))) == 0);
  const double ref_wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // Random moments from process start to 90 % of what an uninterrupted study
  // would still need (some land before the store exists or while it is
  // created); the seed is printed
  // so that a failure can be replayed with DCA_CRASH_SEED.
  const char* seed_env = std::getenv("DCA_CRASH_SEED");
  const unsigned seed =
      seed_env ? static_cast<unsigned>(std::stoul(seed_env)) : std::random_device{}();
  INFO("DCA_CRASH_SEED=" << seed << ", uninterrupted study " << ref_wall << " s");
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> moment(0.0, 0.9 * ref_wall);
  int kills = 0, finished = 0;
  double scale = 1.0;
  std::vector<std::int64_t> stored_after_kill;
  for (int attempt = 0; attempt < 12 && kills < 6 && !finished; ++attempt) {
    const pid_t pid = spawn(command(db));
    REQUIRE(pid > 0);
    // Scaled by the share of runs left, so that later kills still land.
    const double left = 1.0 - static_cast<double>(stored_runs(db.str())) / 6.0;
    std::this_thread::sleep_for(
        std::chrono::duration<double>(moment(rng) * scale * std::max(0.2, left)));
    int status = 0;
    bool ended = waitpid(pid, &status, WNOHANG) == pid;
    if (!ended) {
      kill(pid, SIGKILL);
      const int rc = wait_exit(pid);
      if (rc != -SIGKILL) REQUIRE(rc == 0);  // it ended just before the kill
      ended = rc == 0;
    } else {
      REQUIRE(WIFEXITED(status));
      REQUIRE(WEXITSTATUS(status) == 0);
    }
    if (ended) {
      if (kills > 0) {
        finished = 1;
        break;
      }
      // Done before the first kill (faster than while the reference was
      // timed, on a loaded machine): start again with earlier kills.
      for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(db.str() + ext);
      scale *= 0.5;
      continue;
    }
    ++kills;
    stored_after_kill.push_back(stored_runs(db.str()));
    if (std::filesystem::exists(db.str())) {
      dca::db::Store store(db.str());
      CHECK(integrity(store) == "ok");
    }
  }
  std::string progress;
  for (auto n : stored_after_kill) progress += std::to_string(n) + " ";
  INFO(kills << " kills; runs stored after each: " << progress);
  CHECK(kills >= 1);
  if (!finished) REQUIRE(wait_exit(spawn(command(db))) == 0);

  dca::db::Store store(db.str());
  CHECK(integrity(store) == "ok");
  CHECK(store.run_count() == 6);
  CHECK(scalar(store, "SELECT count(DISTINCT hash) FROM runs") == 6);
  CHECK(scalar(store, "SELECT count(*) FROM study_runs") == 6);
  CHECK(scalar(store, "SELECT count(*) FROM samples WHERE run_id NOT IN (SELECT id FROM runs)") ==
        0);
  const auto got = results_by_hash(db.str()), want = results_by_hash(ref_db.str());
  REQUIRE(got.size() == want.size());
  for (const auto& [hash, text] : want) {
    INFO("run " << hash);
    REQUIRE(got.count(hash));
    CHECK(got.at(hash) == text);
  }
}
