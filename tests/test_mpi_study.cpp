// Distributed studies (studies/mpi_study.hpp): `mpirun -n 3 dca study` stores
// what a local study stores, and a worker killed mid-study loses only what was
// in flight: the same command then completes every run exactly once. Built
// where CMake found MPI and an mpirun (DCA_MPIEXEC).
#ifdef DCA_MPIEXEC
#include <catch2/catch.hpp>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "tests/process_helpers.hpp"
#include "tests/temp_path.hpp"

using nlohmann::json;
using namespace dca::test;

namespace {

// Six small droplets of different lengths (so they finish out of order), one
// thread each.
json mpi_spec() {
  return {
      {"name", "mpi"},
      {"scene", std::string(DCA_SOURCE_DIR) + "/scenes/free_droplet_quick.json"},
      {"set", {{"geometry.blocks", json::array({{{"phase", "liquid"}, {"cells", {12, 12}}}})}}},
      {"stop", {{"steady", nullptr}}},
      {"vary", {{{"param", "time.t_max"}, {"values", {0.01, 0.002, 0.012, 0.003, 0.008, 0.004}}}}}};
}

std::vector<std::string> mpirun(int ranks, const std::string& spec, const std::string& db,
                                bool recovery = false) {
  std::vector<std::string> a{DCA_MPIEXEC, "-n", std::to_string(ranks), "--oversubscribe"};
  if (recovery) a.push_back("--enable-recovery");
  if (geteuid() == 0) a.push_back("--allow-run-as-root");
  for (const char* x : {DCA_EXE, "study"}) a.push_back(x);
  for (const auto& x : {spec, std::string("--db"), db, std::string("--threads"), std::string("1"),
                        std::string("-q")})
    a.push_back(x);
  if (recovery)
    for (const char* x : {"--worker-timeout", "2"}) a.push_back(x);
  return a;
}

std::vector<std::string> local(const std::string& spec, const std::string& db) {
  return {DCA_EXE, "study", spec, "--db", db, "--jobs", "1", "--threads", "1", "-q"};
}

}  // namespace

TEST_CASE("MPI: mpirun -n 3 dca study stores the same results as a local study", "[mpi]") {
  TempPath ref, db, spec(".json");
  write_file(spec.str(), mpi_spec().dump());
  REQUIRE(wait_exit(spawn(local(spec.str(), ref.str()))) == 0);
  REQUIRE(wait_exit(spawn(mpirun(3, spec.str(), db.str()))) == 0);
  const auto got = results_by_hash(db.str()), want = results_by_hash(ref.str());
  CHECK(got.size() == 6);
  CHECK(got == want);
  dca::db::Store store(db.str());
  CHECK(scalar(store, "SELECT count(*) FROM study_runs") == 6);
  // A rerun under mpirun reuses everything.
  REQUIRE(wait_exit(spawn(mpirun(2, spec.str(), db.str()))) == 0);
  CHECK(store.run_count() == 6);
}

TEST_CASE("MPI: a worker killed mid-study loses only runs in flight; the same command completes",
          "[mpi][crash]") {
  TempPath ref, db, spec(".json");
  write_file(spec.str(), mpi_spec().dump());
  REQUIRE(wait_exit(spawn(local(spec.str(), ref.str()))) == 0);
  // Rank 2 kills itself when its second run arrives; mpirun then ends the job.
  const int rc = wait_exit(spawn(mpirun(3, spec.str(), db.str()), "DCA_FAULT_KILL_WORKER", "2:2"));
  CHECK(rc != 0);
  {
    dca::db::Store store(db.str());
    CHECK(integrity(store) == "ok");
    const auto stored = store.run_count();
    INFO("runs stored when the worker died: " << stored);
    CHECK(stored >= 1);
    CHECK(stored < 6);
    CHECK(scalar(store, "SELECT count(*) FROM samples WHERE run_id NOT IN (SELECT id FROM runs)") ==
          0);
  }
  REQUIRE(wait_exit(spawn(mpirun(3, spec.str(), db.str()))) == 0);
  dca::db::Store store(db.str());
  CHECK(store.run_count() == 6);
  CHECK(scalar(store, "SELECT count(DISTINCT hash) FROM runs") == 6);
  CHECK(scalar(store, "SELECT count(*) FROM study_runs") == 6);
  CHECK(results_by_hash(db.str()) == results_by_hash(ref.str()));
}

namespace {

// The pid of the job's rank 0 for the store `db` (its environment names its rank).
pid_t rank0_of(const std::string& db) {
  for (const auto& e : std::filesystem::directory_iterator("/proc")) {
    const std::string name = e.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string cmd = read_text(e.path().string() + "/cmdline");
    if (cmd.find(db) == std::string::npos || cmd.find("study") == std::string::npos ||
        cmd.find(DCA_MPIEXEC) != std::string::npos)
      continue;
    const std::string env = read_text(e.path().string() + "/environ");
    if (env.find(std::string("OMPI_COMM_WORLD_RANK=0") + '\0') != std::string::npos)
      return static_cast<pid_t>(std::stol(name));
  }
  return 0;
}

}  // namespace

TEST_CASE("MPI: SIGTERM to rank 0 stops the study: 143, the mpirun resume hint, a whole store",
          "[mpi][crash]") {
  TempPath ref, db, spec(".json"), log(".log");
  json s = mpi_spec();
  s["vary"][0]["values"] = {0.002, 0.06, 0.061, 0.062, 0.063, 0.064};
  write_file(spec.str(), s.dump());
  REQUIRE(wait_exit(spawn(local(spec.str(), ref.str()))) == 0);
  auto args = mpirun(3, spec.str(), db.str());
  for (const char* x : {"--grace", "0"}) args.push_back(x);
  const pid_t job = spawn_logged(args, log.str());
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (stored_runs(db.str()) < 1 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const pid_t rank0 = rank0_of(db.str());
  REQUIRE(rank0 > 0);
  kill(rank0, SIGTERM);
  CHECK(wait_exit(job) == 143);
  const std::string out = read_text(log.str());
  INFO(out);
  CHECK(out.find("interrupted by SIGTERM") != std::string::npos);
  CHECK(out.find("mpirun -n 3 dca study " + spec.str() + " --db " + db.str()) != std::string::npos);
  {
    dca::db::Store store(db.str());
    CHECK(integrity(store) == "ok");
    CHECK(store.run_count() >= 1);
    CHECK(store.run_count() < 6);
  }
  REQUIRE(wait_exit(spawn(local(spec.str(), db.str()))) == 0);
  CHECK(results_by_hash(db.str()) == results_by_hash(ref.str()));
}

TEST_CASE("MPI: a run the engine refuses is stored as failed and not retried", "[mpi]") {
  TempPath db, spec(".json");
  json bad = mpi_spec();
  bad["set"]["time.dt"] = 1e-3;  // above the CFL limit: refused before the first step
  bad["vary"][0]["values"] = {0.002, 0.003};
  write_file(spec.str(), bad.dump());
  CHECK(wait_exit(spawn(mpirun(3, spec.str(), db.str()))) == 2);
  {
    dca::db::Store store(db.str());
    CHECK(store.run_count() == 2);
    CHECK(scalar(store, "SELECT count(*) FROM runs WHERE termination = 'refused'") == 2);
  }
  // The same command reuses the failed runs instead of running them again.
  CHECK(wait_exit(spawn(mpirun(3, spec.str(), db.str()))) == 2);
  dca::db::Store store(db.str());
  CHECK(store.run_count() == 2);
}

TEST_CASE(
    "MPI: under --enable-recovery a lost worker's run goes to another and the study ends whole",
    "[mpi][crash]") {
  TempPath ref, db, spec(".json");
  write_file(spec.str(), mpi_spec().dump());
  REQUIRE(wait_exit(spawn(local(spec.str(), ref.str()))) == 0);
  // Rank 2 dies on its second run; rank 0 hears nothing from it for 2 s, marks
  // it lost and hands the run to rank 1. (Open MPI 4.1's mpirun then returns 0
  // although dca ends the job with MPI_Abort(3); the store is what counts.)
  wait_exit(spawn(mpirun(3, spec.str(), db.str(), true), "DCA_FAULT_KILL_WORKER", "2:2"));
  dca::db::Store store(db.str());
  CHECK(integrity(store) == "ok");
  CHECK(store.run_count() == 6);
  CHECK(scalar(store, "SELECT count(*) FROM study_runs") == 6);
  CHECK(results_by_hash(db.str()) == results_by_hash(ref.str()));
}
#endif
