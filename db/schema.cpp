#include "db/schema.hpp"

namespace dca::db {
namespace {

// Version 1: studies, runs, their link and samples.
const char* const kSchemaV1 = R"sql(
CREATE TABLE studies (
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL,
  type TEXT NOT NULL,
  spec_json TEXT NOT NULL,
  spec_hash TEXT NOT NULL,
  created TEXT NOT NULL,
  UNIQUE (name, spec_hash)
);
CREATE TABLE runs (
  id INTEGER PRIMARY KEY,
  hash TEXT NOT NULL UNIQUE,
  scene_name TEXT NOT NULL,
  scene_json TEXT NOT NULL,
  engine_version TEXT NOT NULL,
  git_hash TEXT NOT NULL,
  build_type TEXT NOT NULL,
  threads INTEGER NOT NULL,
  started TEXT NOT NULL,
  finished TEXT NOT NULL,
  wall_s REAL NOT NULL,
  steps INTEGER NOT NULL,
  t_end REAL NOT NULL,
  particles INTEGER NOT NULL,
  termination TEXT NOT NULL,
  detail TEXT NOT NULL,
  summary_json TEXT NOT NULL,
  warnings_json TEXT NOT NULL
);
CREATE TABLE study_runs (
  study_id INTEGER NOT NULL REFERENCES studies(id),
  run_id INTEGER NOT NULL REFERENCES runs(id),
  point_json TEXT NOT NULL,
  PRIMARY KEY (study_id, run_id)
);
CREATE TABLE samples (
  run_id INTEGER NOT NULL REFERENCES runs(id),
  seq INTEGER NOT NULL,
  t REAL NOT NULL,
  step INTEGER NOT NULL,
  theta_left REAL, theta_right REAL, theta_mean REAL,
  contact_left REAL, contact_right REAL,
  v_t REAL, ca REAL, gamma REAL, radius REAL, pressure_bulk REAL,
  data_json TEXT NOT NULL,
  PRIMARY KEY (run_id, seq)
);
)sql";

// Version 2: calibrations and fits, each linked to the runs it used.
const char* const kSchemaV2 = R"sql(
CREATE TABLE calibrations (
  id INTEGER PRIMARY KEY,
  study_id INTEGER REFERENCES studies(id),
  kind TEXT NOT NULL,
  result_json TEXT NOT NULL,
  created TEXT NOT NULL
);
CREATE TABLE calibration_runs (
  calibration_id INTEGER NOT NULL REFERENCES calibrations(id),
  run_id INTEGER NOT NULL REFERENCES runs(id),
  PRIMARY KEY (calibration_id, run_id)
);
CREATE TABLE fits (
  id INTEGER PRIMARY KEY,
  study_id INTEGER REFERENCES studies(id),
  kind TEXT NOT NULL,
  result_json TEXT NOT NULL,
  created TEXT NOT NULL
);
CREATE TABLE fit_runs (
  fit_id INTEGER NOT NULL REFERENCES fits(id),
  run_id INTEGER NOT NULL REFERENCES runs(id),
  PRIMARY KEY (fit_id, run_id)
);
CREATE INDEX study_runs_run ON study_runs(run_id);
)sql";

// Version 3: each run's final particle state, for figures (x, y float32 and
// phase uint8, little-endian arrays of n).
const char* const kSchemaV3 = R"sql(
CREATE TABLE snapshots (
  run_id INTEGER PRIMARY KEY REFERENCES runs(id),
  t REAL NOT NULL,
  n INTEGER NOT NULL,
  x BLOB NOT NULL,
  y BLOB NOT NULL,
  phase BLOB NOT NULL
);
)sql";

// Version 4: the physics version of each run (core/physics_version.hpp); 0
// for runs stored before it was recorded, whose hashes a current dca no longer
// produces, so they are kept but never reused.
const char* const kSchemaV4 = R"sql(
ALTER TABLE runs ADD COLUMN physics_version INTEGER NOT NULL DEFAULT 0;
)sql";

}  // namespace

const std::vector<const char*>& schema_migrations() {
  static const std::vector<const char*> m{kSchemaV1, kSchemaV2, kSchemaV3, kSchemaV4};
  return m;
}

}  // namespace dca::db
