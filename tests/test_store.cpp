// The store (db/store.hpp): round trips of every record type, migration from
// the version-1 schema, refusal of a newer schema, a run stored exactly once,
// export tables (docs/design.md "Store", issue: study manager).
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <vector>

#include "db/store.hpp"
#include "tests/temp_path.hpp"

using dca::db::Database;
using dca::db::DbError;
using dca::db::ResultRecord;
using dca::db::RunRecord;
using dca::db::SampleRecord;
using dca::db::SnapshotRecord;
using dca::db::Store;
using dca::test::TempPath;

namespace {

RunRecord sample_run(const std::string& hash) {
  RunRecord r;
  r.hash = hash;
  r.scene_name = "tube";
  r.scene_json = R"({"material":{"eta":0.04}})";
  r.engine_version = "0.1.0";
  r.git_hash = "abc123";
  r.build_type = "Release";
  r.threads = 2;
  r.started = "2026-12-13T20:00:00Z";
  r.finished = "2026-12-13T20:01:00Z";
  r.wall_s = 60.5;
  r.steps = 1234;
  r.t_end = 0.0625;
  r.particles = 7136;
  r.termination = "steady";
  r.detail = "theta_d standard error 0.19 deg";
  r.summary_json = R"({"ca":0.0031,"theta_d":68.2})";
  r.warnings_json = R"(["a warning, with a comma"])";
  return r;
}

std::vector<SampleRecord> some_samples() {
  return {{0.01,
           100,
           {{"theta_left", 67.5},
            {"theta_right", 68.5},
            {"y_contact_left", 1e-3},
            {"v_t", 0.02},
            {"ca", 0.003}}},
          {0.02, 200, {{"theta_left", NAN}, {"theta_right", 69.0}, {"x_contact_left", 2e-3}}}};
}

std::int64_t count(Database& db, const std::string& sql) {
  dca::db::Statement st(db, sql);
  return st.step() ? st.column_int(0) : -1;
}

}  // namespace

TEST_CASE("Store: round trip of studies, runs, samples, calibrations and fits", "[db][store]") {
  TempPath t;
  std::int64_t study = 0, run = 0;
  {
    Store s(t.str());
    study = s.ensure_study("fig6", "sweep", R"({"name":"fig6"})", "h1");
    CHECK(s.ensure_study("fig6", "sweep", R"({"name":"fig6"})", "h1") == study);
    CHECK(s.ensure_study("fig6", "sweep", R"({"name":"fig6","x":1})", "h2") != study);
    run = s.store_run(sample_run("aaa"), some_samples(), study, R"({"substrate.speed":0.02})");
    ResultRecord cal;
    cal.study_id = study;
    cal.kind = "surface_tension";
    cal.result_json = R"({"alpha1_for_target":5.3e-4})";
    cal.run_ids = {run};
    s.store_calibration(cal);
    ResultRecord fit;
    fit.kind = "power_law";
    fit.result_json = R"({"A":1.5,"B":0.5})";
    fit.run_ids = {run};
    s.store_fit(fit);
  }
  Store s(t.str());  // reopened: everything came from the file
  const auto st = s.study("fig6");
  REQUIRE(st);
  CHECK(st->spec_hash == "h2");  // the latest study of that name
  CHECK(s.studies().size() == 2);
  const auto r = s.find_run("aaa");
  REQUIRE(r);
  const RunRecord want = sample_run("aaa");
  CHECK(r->id == run);
  CHECK(s.run(run)->hash == "aaa");
  CHECK_FALSE(s.run(run + 100));
  CHECK(r->scene_json == want.scene_json);
  CHECK(r->engine_version == want.engine_version);
  CHECK(r->git_hash == want.git_hash);
  CHECK(r->threads == 2);
  CHECK(r->started == want.started);
  CHECK(r->finished == want.finished);
  CHECK(r->wall_s == want.wall_s);
  CHECK(r->steps == want.steps);
  CHECK(r->t_end == want.t_end);
  CHECK(r->particles == want.particles);
  CHECK(r->termination == want.termination);
  CHECK(r->detail == want.detail);
  CHECK(r->summary_json == want.summary_json);
  CHECK(r->warnings_json == want.warnings_json);
  CHECK(s.runs(study).size() == 1);
  CHECK(s.runs(st->id).empty());

  const auto smp = s.samples(run);
  REQUIRE(smp.size() == 2);
  CHECK(smp[0].t == 0.01);
  CHECK(smp[0].step == 100);
  REQUIRE(smp[0].values.size() == 5);
  CHECK(smp[0].values[0].first == "theta_left");
  CHECK(smp[0].values[0].second == 67.5);
  CHECK(smp[0].values[2].second == 1e-3);
  CHECK(std::isnan(smp[1].values[0].second));  // NaN is stored as null, read as NaN
  // The named columns: a tube's y_contact and a drop's x_contact share contact_left.
  CHECK(count(s.database(), "SELECT count(*) FROM samples WHERE contact_left IS NOT NULL") == 2);
  CHECK(count(s.database(), "SELECT count(*) FROM samples WHERE theta_left IS NULL") == 1);

  const auto cal = s.latest_calibration("surface_tension");
  REQUIRE(cal);
  CHECK(cal->result_json == R"({"alpha1_for_target":5.3e-4})");
  CHECK(cal->study_id == study);
  CHECK(cal->run_ids == std::vector<std::int64_t>{run});
  CHECK_FALSE(s.latest_calibration("contact_angle"));
  const auto fits = s.fits();
  REQUIRE(fits.size() == 1);
  CHECK(fits[0].kind == "power_law");
  CHECK_FALSE(fits[0].study_id);
  CHECK(fits[0].run_ids == std::vector<std::int64_t>{run});
}

TEST_CASE("Store: a run with the same hash is stored once and only linked again", "[db][store]") {
  TempPath t;
  Store s(t.str());
  const auto a = s.ensure_study("a", "sweep", "{}", "ha");
  const auto b = s.ensure_study("b", "sweep", "{}", "hb");
  const auto id1 = s.store_run(sample_run("same"), some_samples(), a);
  RunRecord other = sample_run("same");
  other.wall_s = 1;  // another process's copy of the same run
  const auto id2 = s.store_run(other, some_samples(), b);
  CHECK(id1 == id2);
  CHECK(s.run_count() == 1);
  CHECK(s.find_run("same")->wall_s == 60.5);
  CHECK(s.samples(id1).size() == 2);
  CHECK(s.runs(a).size() == 1);
  CHECK(s.runs(b).size() == 1);
}

TEST_CASE("Store: migrates a version-1 store and keeps its runs", "[db][store]") {
  TempPath t;
  {
    Database db(t.str());
    Store::migrate(db, 1);
    REQUIRE(db.user_version() == 1);
    db.exec(
        "INSERT INTO runs (hash, scene_name, scene_json, engine_version, git_hash, build_type, "
        "threads, started, finished, wall_s, steps, t_end, particles, termination, detail, "
        "summary_json, warnings_json) VALUES ('old', 'drop', '{}', '0.0.9', 'g', 'Release', 1, "
        "'s', 'f', 2.5, 10, 0.1, 900, 'time_limit', '', '{\"gamma\":0.25}', '[]');");
    // Version 1 has no calibrations table.
    CHECK_THROWS_AS(db.exec("SELECT * FROM calibrations;"), DbError);
  }
  Store s(t.str());
  CHECK(s.database().user_version() == Store::kSchemaVersion);
  const auto r = s.find_run("old");
  REQUIRE(r);
  CHECK(r->summary_json == R"({"gamma":0.25})");
  ResultRecord cal;
  cal.kind = "surface_tension";
  cal.result_json = "{}";
  cal.run_ids = {r->id};
  CHECK(s.store_calibration(cal) > 0);
  CHECK(s.latest_calibration("surface_tension")->run_ids.size() == 1);
}

TEST_CASE("Store: a schema newer than this dca is refused and left intact", "[db][store]") {
  TempPath t;
  {
    Store s(t.str());
    s.store_run(sample_run("keep"), {});
    s.database().exec("PRAGMA user_version = 99;");
  }
  CHECK_THROWS_WITH(Store(t.str()), Catch::Contains("newer than this dca"));
  Database db(t.str());
  CHECK(db.user_version() == 99);
  CHECK(count(db, "SELECT count(*) FROM runs") == 1);
}

TEST_CASE("Store: export tables list their columns and refuse unknown names", "[db][store]") {
  TempPath t;
  Store s(t.str());
  const auto study = s.ensure_study("x", "sweep", "{}", "h");
  s.store_run(sample_run("r1"), some_samples(), study);
  const auto tab = s.table("samples", study);
  CHECK(tab.rows.size() == 2);
  CHECK(std::find(tab.columns.begin(), tab.columns.end(), "theta_left") != tab.columns.end());
  CHECK(s.table("runs").rows.size() == 1);
  CHECK(s.table("fits").rows.empty());
  CHECK_FALSE(s.table("fits").columns.empty());
  CHECK_THROWS_WITH(s.table("users"), Catch::Contains("allowed studies, runs"));
}

TEST_CASE("Store: a run's snapshot round-trips in one transaction with the run", "[db][store]") {
  TempPath t;
  Store s(t.str());
  SnapshotRecord snap;
  snap.t = 0.25;
  snap.x = {0.0f, 1.5e-3f, -2.25e-4f};
  snap.y = {1e-3f, 2e-3f, 3e-3f};
  snap.phase = {0, 1, 0};
  const auto id = s.store_run(sample_run("snap"), some_samples(), {}, "{}", &snap);
  const auto back = s.snapshot(id);
  REQUIRE(back);
  CHECK(back->t == 0.25);
  CHECK(back->x == snap.x);
  CHECK(back->y == snap.y);
  CHECK(back->phase == snap.phase);
  // A run without one has none; a second store of the same hash keeps the first.
  const auto plain = s.store_run(sample_run("plain"), some_samples());
  CHECK_FALSE(s.snapshot(plain));
  SnapshotRecord other = snap;
  other.x = {9.0f, 9.0f, 9.0f};
  CHECK(s.store_run(sample_run("snap"), some_samples(), {}, "{}", &other) == id);
  CHECK(s.snapshot(id)->x == snap.x);
  // Mismatched arrays are refused and leave no run behind.
  SnapshotRecord bad = snap;
  bad.phase.pop_back();
  CHECK_THROWS_AS(s.store_run(sample_run("bad"), some_samples(), {}, "{}", &bad), DbError);
  CHECK_FALSE(s.find_run("bad"));
}

// Four processes that open the same new file at once: every one must get the
// store (SQLite's switch to WAL fails at once, without the busy timeout, for a
// process that meets another's lock; before dca retried it, 4 openers of 200
// fresh files failed 11 times here, and CI once failed so).
TEST_CASE("Store: processes opening one new file together all get the store", "[db][store]") {
  constexpr int kFiles = 60, kProcs = 4;
  int failed = 0;
  for (int f = 0; f < kFiles; ++f) {
    TempPath t;
    int gate[2];
    REQUIRE(pipe(gate) == 0);
    std::vector<pid_t> kids;
    for (int k = 0; k < kProcs; ++k) {
      const pid_t pid = fork();
      REQUIRE(pid >= 0);
      if (pid == 0) {
        close(gate[1]);
        char c;
        while (read(gate[0], &c, 1) > 0) {
        }
        int rc = 0;
        try {
          Store s(t.str());
          rc = s.database().user_version() == Store::kSchemaVersion ? 0 : 2;
        } catch (const DbError&) {
          rc = 1;
        }
        _exit(rc);
      }
      kids.push_back(pid);
    }
    close(gate[0]);
    close(gate[1]);  // all children start now
    for (const pid_t pid : kids) {
      int status = 0;
      waitpid(pid, &status, 0);
      if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) ++failed;
    }
  }
  CHECK(failed == 0);
}
