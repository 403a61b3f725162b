// The dca store: studies, runs with their samples, calibrations and fits in one
// SQLite file (WAL mode), schema versioned by PRAGMA user_version and migrated
// on open. db/SCHEMA.md documents the tables. A run and its samples are written
// in one transaction, so a killed process leaves every stored run whole and no
// half-written one.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "db/sqlite_db.hpp"

namespace dca::db {

struct RunRecord {
  std::int64_t id = 0;
  std::string hash;  // SHA-256 of the canonical resolved scene + physics version
  std::string scene_name;
  std::string scene_json;  // the fully resolved scene
  std::string engine_version, git_hash, build_type;
  int physics_version = 0;  // core::kPhysicsVersion of the engine that ran it
  int threads = 0;
  std::string started, finished;  // UTC, ISO 8601
  double wall_s = 0, t_end = 0;
  std::int64_t steps = 0, particles = 0;
  std::string termination, detail;
  std::string summary_json = "{}";  // the run's measured quantities
  std::string warnings_json = "[]";
};

// A run's final particle state (table snapshots): positions in float32, the
// phase as 0 liquid / 1 solid, ordered by particle id.
struct SnapshotRecord {
  double t = 0;
  std::vector<float> x, y;
  std::vector<std::uint8_t> phase;
};

struct SampleRecord {
  double t = 0;
  std::int64_t step = 0;
  std::vector<std::pair<std::string, double>> values;
};

struct StudyRecord {
  std::int64_t id = 0;
  std::string name, type, spec_json, spec_hash, created;
};

// A calibration (alpha1 -> gamma, alpha2 -> theta_s) or a fit (power law,
// inversion): its result as JSON, linked to the runs it used.
struct ResultRecord {
  std::int64_t id = 0;
  std::optional<std::int64_t> study_id;
  std::string kind;  // calibrations: surface_tension | contact_angle; fits: the model
  std::string result_json;
  std::string created;
  std::vector<std::int64_t> run_ids;
};

// One cell of an exported table, typed as SQLite stores it.
struct Value {
  enum class Kind { null, integer, real, text } kind = Kind::null;
  std::int64_t i = 0;
  double d = 0;
  std::string s;
};
struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<Value>> rows;
};

class Store {
 public:
  static constexpr int kSchemaVersion = 4;

  // Opens or creates the store and migrates it to kSchemaVersion. Throws
  // DbError for a file that is not SQLite, or whose schema is newer than this
  // dca (written by a later version: refusing keeps its data intact).
  explicit Store(const std::string& path);
  // Opens an existing store for reading only (dca export): no migration, no
  // write lock; a schema other than kSchemaVersion is a DbError saying what to do.
  static Store read_only(const std::string& path);

  // Applies the migrations from the file's version up to `target` (tests build
  // older schemas with it). All pending migrations run in one transaction.
  static void migrate(Database& db, int target = kSchemaVersion);

  Database& database() { return db_; }

  // Returns the id of the study with this name and spec hash, creating it.
  std::int64_t ensure_study(const std::string& name, const std::string& type,
                            const std::string& spec_json, const std::string& spec_hash);
  std::optional<StudyRecord> study(const std::string& name);
  std::vector<StudyRecord> studies();

  std::optional<RunRecord> find_run(const std::string& hash);
  std::optional<RunRecord> run(std::int64_t id);
  // Stores a finished run with its samples and links it to the study, in one
  // transaction. If another process stored the same hash meanwhile, keeps that
  // one (a run is stored exactly once) and only links it. Returns the run id.
  std::int64_t store_run(const RunRecord& run, const std::vector<SampleRecord>& samples,
                         std::optional<std::int64_t> study_id = {},
                         const std::string& point_json = "{}",
                         const SnapshotRecord* snapshot = nullptr);
  std::optional<SnapshotRecord> snapshot(std::int64_t run_id);
  void link_run(std::int64_t study_id, std::int64_t run_id, const std::string& point_json);
  std::vector<RunRecord> runs(std::optional<std::int64_t> study_id = {});
  std::vector<SampleRecord> samples(std::int64_t run_id);
  std::int64_t run_count();

  std::int64_t store_calibration(const ResultRecord& r);
  std::optional<ResultRecord> latest_calibration(const std::string& kind);
  // The latest contact-angle calibration made in `geometry` ("sessile" or
  // "tube"); one stored without a geometry (before there was a choice) is sessile.
  std::optional<ResultRecord> latest_contact_angle_calibration(const std::string& geometry);
  std::int64_t store_fit(const ResultRecord& r);
  std::vector<ResultRecord> fits();

  // Tables `dca export` may write, and one table's rows (all, or those of one
  // study). Throws DbError naming the allowed tables for any other name.
  static const std::vector<std::string>& exportable_tables();
  Table table(const std::string& name, std::optional<std::int64_t> study_id = {});

 private:
  std::int64_t store_result(const char* table, const char* link_table, const char* link_col,
                            const ResultRecord& r);
  std::optional<ResultRecord> read_result(const char* table, const char* link_table,
                                          const char* link_col, Statement& st);
  struct ReadOnlyTag {};
  Store(const std::string& path, ReadOnlyTag);
  Database db_;
  int commits_ = 0;  // runs this Store wrote (for fault injection)
};

// UTC now as "2026-12-13T20:47:41Z".
std::string utc_now();

// The store a study writes: opened (and migrated), created with its folder
// if absent (dca study, dca calibrate --db, the Python module).
Store open_store(const std::string& path);

}  // namespace dca::db
