#include "db/store.hpp"
#include "db/schema.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <set>

namespace dca::db {
namespace {

// Sample keys with a column of their own (the rest are in data_json); a tube's
// contact line is a height, a sessile drop's a position along the substrate.
struct Named {
  const char* column;
  std::vector<const char*> keys;
};
const std::vector<Named>& named_columns() {
  static const std::vector<Named> n{{"theta_left", {"theta_left"}},
                                    {"theta_right", {"theta_right"}},
                                    {"theta_mean", {"theta_mean"}},
                                    {"contact_left", {"x_contact_left", "y_contact_left"}},
                                    {"contact_right", {"x_contact_right", "y_contact_right"}},
                                    {"v_t", {"v_t"}},
                                    {"ca", {"ca"}},
                                    {"gamma", {"gamma"}},
                                    {"radius", {"radius"}},
                                    {"pressure_bulk", {"pressure_bulk"}}};
  return n;
}

// JSON text for a sample's values: non-finite numbers become null.
std::string values_json(const std::vector<std::pair<std::string, double>>& values) {
  std::string s = "{";
  char buf[40];
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (k) s += ',';
    s += '"';
    for (char c : values[k].first) {
      if (c == '"' || c == '\\') s += '\\';
      s += c;
    }
    s += "\":";
    if (std::isfinite(values[k].second)) {
      std::snprintf(buf, sizeof buf, "%.17g", values[k].second);
      s += buf;
    } else {
      s += "null";
    }
  }
  return s + "}";
}

// The inverse for the flat objects values_json writes.
std::vector<std::pair<std::string, double>> parse_values_json(const std::string& s) {
  std::vector<std::pair<std::string, double>> out;
  std::size_t p = 0;
  while ((p = s.find('"', p)) != std::string::npos) {
    std::string key;
    for (++p; p < s.size() && s[p] != '"'; ++p) {
      if (s[p] == '\\') ++p;
      key += s[p];
    }
    p = s.find(':', p) + 1;
    const std::size_t e = s.find_first_of(",}", p);
    const std::string v = s.substr(p, e - p);
    out.emplace_back(key, v == "null" ? std::nan("") : std::strtod(v.c_str(), nullptr));
    p = e;
  }
  return out;
}

RunRecord read_run(Statement& st) {
  RunRecord r;
  int c = 0;
  r.id = st.column_int(c++);
  r.hash = st.column_text(c++);
  r.scene_name = st.column_text(c++);
  r.scene_json = st.column_text(c++);
  r.engine_version = st.column_text(c++);
  r.git_hash = st.column_text(c++);
  r.build_type = st.column_text(c++);
  r.threads = static_cast<int>(st.column_int(c++));
  r.started = st.column_text(c++);
  r.finished = st.column_text(c++);
  r.wall_s = st.column_double(c++);
  r.steps = st.column_int(c++);
  r.t_end = st.column_double(c++);
  r.particles = st.column_int(c++);
  r.termination = st.column_text(c++);
  r.detail = st.column_text(c++);
  r.summary_json = st.column_text(c++);
  r.warnings_json = st.column_text(c++);
  r.physics_version = static_cast<int>(st.column_int(c++));
  return r;
}
const char* const kRunColumns =
    "id, hash, scene_name, scene_json, engine_version, git_hash, build_type, threads, started, "
    "finished, wall_s, steps, t_end, particles, termination, detail, summary_json, warnings_json, "
    "physics_version";

}  // namespace

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

void Store::migrate(Database& db, int target) {
  const int n = static_cast<int>(schema_migrations().size());
  if (target < 0 || target > n) throw DbError("no schema version " + std::to_string(target));
  // The write lock first: two processes opening a new file migrate it once.
  Transaction tx(db);
  const int from = db.user_version();
  if (from > n)
    throw DbError("database '" + db.path() + "' has schema version " + std::to_string(from) +
                  ", newer than this dca (" + std::to_string(n) + "): use the dca that wrote it");
  for (int v = from; v < target; ++v) db.exec(schema_migrations()[v]);
  if (target > from) db.exec("PRAGMA user_version = " + std::to_string(target) + ";");
  tx.commit();
}

Store::Store(const std::string& path) : db_(path) {
  migrate(db_);
}

Store::Store(const std::string& path, ReadOnlyTag) : db_(path, 60000, true) {
  const int v = db_.user_version();
  if (v != kSchemaVersion)
    throw DbError("database '" + path + "' has schema version " + std::to_string(v) + ", not " +
                  std::to_string(kSchemaVersion) +
                  (v < kSchemaVersion ? ": open it once with dca study or dca calibrate --db to "
                                        "migrate it (or it is not a dca store)"
                                      : ": it was written by a later dca"));
}

Store Store::read_only(const std::string& path) {
  return Store(path, ReadOnlyTag{});
}

std::int64_t Store::ensure_study(const std::string& name, const std::string& type,
                                 const std::string& spec_json, const std::string& spec_hash) {
  Transaction tx(db_);
  Statement ins(db_,
                "INSERT OR IGNORE INTO studies (name, type, spec_json, spec_hash, created) "
                "VALUES (?, ?, ?, ?, ?)");
  ins.bind(1, name).bind(2, type).bind(3, spec_json).bind(4, spec_hash).bind(5, utc_now()).run();
  Statement sel(db_, "SELECT id FROM studies WHERE name = ? AND spec_hash = ?");
  sel.bind(1, name).bind(2, spec_hash);
  if (!sel.step()) db_.fail("study not found after insert");
  const std::int64_t id = sel.column_int(0);
  tx.commit();
  return id;
}

namespace {
StudyRecord read_study(Statement& st) {
  return {st.column_int(0),  st.column_text(1), st.column_text(2),
          st.column_text(3), st.column_text(4), st.column_text(5)};
}
}  // namespace

std::optional<StudyRecord> Store::study(const std::string& name) {
  Statement st(db_,
               "SELECT id, name, type, spec_json, spec_hash, created FROM studies WHERE name = ? "
               "ORDER BY id DESC LIMIT 1");
  st.bind(1, name);
  if (!st.step()) return std::nullopt;
  return read_study(st);
}

std::vector<StudyRecord> Store::studies() {
  Statement st(db_,
               "SELECT id, name, type, spec_json, spec_hash, created FROM studies ORDER BY id");
  std::vector<StudyRecord> out;
  while (st.step()) out.push_back(read_study(st));
  return out;
}

std::optional<RunRecord> Store::run(std::int64_t id) {
  Statement st(db_, std::string("SELECT ") + kRunColumns + " FROM runs WHERE id = ?");
  st.bind(1, id);
  if (!st.step()) return std::nullopt;
  return read_run(st);
}

std::optional<RunRecord> Store::find_run(const std::string& hash) {
  Statement st(db_, std::string("SELECT ") + kRunColumns + " FROM runs WHERE hash = ?");
  st.bind(1, hash);
  if (!st.step()) return std::nullopt;
  return read_run(st);
}

std::int64_t Store::store_run(const RunRecord& r, const std::vector<SampleRecord>& samples,
                              std::optional<std::int64_t> study_id, const std::string& point_json,
                              const SnapshotRecord* snapshot) {
  Transaction tx(db_);
  std::int64_t id = 0;
  {
    Statement sel(db_, "SELECT id FROM runs WHERE hash = ?");
    sel.bind(1, r.hash);
    if (sel.step()) id = sel.column_int(0);
  }
  if (id == 0) {
    Statement ins(db_,
                  "INSERT INTO runs (hash, scene_name, scene_json, engine_version, git_hash, "
                  "build_type, threads, started, finished, wall_s, steps, t_end, particles, "
                  "termination, detail, summary_json, warnings_json, physics_version) VALUES "
                  "(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    ins.bind(1, r.hash).bind(2, r.scene_name).bind(3, r.scene_json).bind(4, r.engine_version);
    ins.bind(5, r.git_hash).bind(6, r.build_type).bind(7, r.threads).bind(8, r.started);
    ins.bind(9, r.finished).bind(10, r.wall_s).bind(11, r.steps).bind(12, r.t_end);
    ins.bind(13, r.particles).bind(14, r.termination).bind(15, r.detail);
    ins.bind(16, r.summary_json).bind(17, r.warnings_json).bind(18, r.physics_version);
    ins.run();
    id = db_.last_insert_id();
    std::string sql = "INSERT INTO samples (run_id, seq, t, step";
    for (const auto& n : named_columns()) sql += std::string(", ") + n.column;
    sql += ", data_json) VALUES (?, ?, ?, ?";
    for (std::size_t k = 0; k < named_columns().size(); ++k) sql += ", ?";
    sql += ", ?)";
    Statement si(db_, sql);
    for (std::size_t s = 0; s < samples.size(); ++s) {
      const auto& smp = samples[s];
      si.bind(1, id).bind(2, static_cast<std::int64_t>(s)).bind(3, smp.t).bind(4, smp.step);
      int k = 5;
      for (const auto& n : named_columns()) {
        std::optional<double> v;
        for (const auto& kv : smp.values)
          if (std::find_if(n.keys.begin(), n.keys.end(),
                           [&](const char* x) { return kv.first == x; }) != n.keys.end())
            v = kv.second;
        si.bind(k++, v);
      }
      si.bind(k++, values_json(smp.values));
      si.run();
    }
    if (snapshot) {
      const std::size_t n = snapshot->x.size();
      if (snapshot->y.size() != n || snapshot->phase.size() != n)
        throw DbError("snapshot of run '" + r.hash.substr(0, 12) +
                      "': x, y, phase differ in length");
      static_assert(std::endian::native == std::endian::little,
                    "snapshots are stored little-endian");
      Statement sn(db_,
                   "INSERT INTO snapshots (run_id, t, n, x, y, phase) VALUES (?, ?, ?, ?, ?, ?)");
      sn.bind(1, id).bind(2, snapshot->t).bind(3, static_cast<std::int64_t>(n));
      sn.bind_blob(4, snapshot->x.data(), n * sizeof(float));
      sn.bind_blob(5, snapshot->y.data(), n * sizeof(float));
      sn.bind_blob(6, snapshot->phase.data(), n);
      sn.run();
    }
  }
  if (study_id) {
    Statement link(
        db_, "INSERT OR IGNORE INTO study_runs (study_id, run_id, point_json) VALUES (?, ?, ?)");
    link.bind(1, *study_id).bind(2, id).bind(3, point_json).run();
  }
  // Fault injection for the crash test: DCA_FAULT_KILL_BEFORE_COMMIT=N kills
  // the process with everything of its N-th run written but not committed.
  if (const char* n = std::getenv("DCA_FAULT_KILL_BEFORE_COMMIT"))
    if (++commits_ == std::atoi(n)) std::raise(SIGKILL);
  tx.commit();
  return id;
}

std::optional<SnapshotRecord> Store::snapshot(std::int64_t run_id) {
  Statement st(db_, "SELECT t, n, x, y, phase FROM snapshots WHERE run_id = ?");
  st.bind(1, run_id);
  if (!st.step()) return std::nullopt;
  SnapshotRecord s;
  s.t = st.column_double(0);
  const auto n = static_cast<std::size_t>(st.column_int(1));
  const std::string x = st.column_blob(2), y = st.column_blob(3), ph = st.column_blob(4);
  if (x.size() != n * sizeof(float) || y.size() != n * sizeof(float) || ph.size() != n)
    throw DbError("snapshot of run " + std::to_string(run_id) +
                  ": blob sizes do not match n = " + std::to_string(n));
  s.x.resize(n);
  s.y.resize(n);
  s.phase.resize(n);
  std::memcpy(s.x.data(), x.data(), x.size());
  std::memcpy(s.y.data(), y.data(), y.size());
  std::memcpy(s.phase.data(), ph.data(), ph.size());
  return s;
}

void Store::link_run(std::int64_t study_id, std::int64_t run_id, const std::string& point_json) {
  Statement link(
      db_, "INSERT OR IGNORE INTO study_runs (study_id, run_id, point_json) VALUES (?, ?, ?)");
  link.bind(1, study_id).bind(2, run_id).bind(3, point_json).run();
}

std::vector<RunRecord> Store::runs(std::optional<std::int64_t> study_id) {
  std::string sql = std::string("SELECT ") + kRunColumns + " FROM runs";
  if (study_id) sql += " WHERE id IN (SELECT run_id FROM study_runs WHERE study_id = ?)";
  sql += " ORDER BY id";
  Statement st(db_, sql);
  if (study_id) st.bind(1, *study_id);
  std::vector<RunRecord> out;
  while (st.step()) out.push_back(read_run(st));
  return out;
}

std::vector<SampleRecord> Store::samples(std::int64_t run_id) {
  Statement st(db_, "SELECT t, step, data_json FROM samples WHERE run_id = ? ORDER BY seq");
  st.bind(1, run_id);
  std::vector<SampleRecord> out;
  while (st.step())
    out.push_back({st.column_double(0), st.column_int(1), parse_values_json(st.column_text(2))});
  return out;
}

std::int64_t Store::run_count() {
  Statement st(db_, "SELECT count(*) FROM runs");
  return st.step() ? st.column_int(0) : 0;
}

std::int64_t Store::store_result(const char* table, const char* link_table, const char* link_col,
                                 const ResultRecord& r) {
  Transaction tx(db_);
  Statement ins(db_, std::string("INSERT INTO ") + table +
                         " (study_id, kind, result_json, created) VALUES (?, ?, ?, ?)");
  if (r.study_id)
    ins.bind(1, *r.study_id);
  else
    ins.bind_null(1);
  ins.bind(2, r.kind).bind(3, r.result_json).bind(4, r.created.empty() ? utc_now() : r.created);
  ins.run();
  const std::int64_t id = db_.last_insert_id();
  Statement link(db_, std::string("INSERT OR IGNORE INTO ") + link_table + " (" + link_col +
                          ", run_id) VALUES (?, ?)");
  for (auto run : r.run_ids) link.bind(1, id).bind(2, run).run();
  tx.commit();
  return id;
}

std::optional<ResultRecord> Store::read_result(const char* /*table*/, const char* link_table,
                                               const char* link_col, Statement& st) {
  if (!st.step()) return std::nullopt;
  ResultRecord r;
  r.id = st.column_int(0);
  if (!st.is_null(1)) r.study_id = st.column_int(1);
  r.kind = st.column_text(2);
  r.result_json = st.column_text(3);
  r.created = st.column_text(4);
  Statement runs(db_, std::string("SELECT run_id FROM ") + link_table + " WHERE " + link_col +
                          " = ? ORDER BY run_id");
  runs.bind(1, r.id);
  while (runs.step()) r.run_ids.push_back(runs.column_int(0));
  return r;
}

std::int64_t Store::store_calibration(const ResultRecord& r) {
  return store_result("calibrations", "calibration_runs", "calibration_id", r);
}

std::optional<ResultRecord> Store::latest_calibration(const std::string& kind) {
  Statement st(db_,
               "SELECT id, study_id, kind, result_json, created FROM calibrations WHERE kind = ? "
               "ORDER BY id DESC LIMIT 1");
  st.bind(1, kind);
  return read_result("calibrations", "calibration_runs", "calibration_id", st);
}

std::optional<ResultRecord> Store::latest_contact_angle_calibration(const std::string& geometry) {
  Statement st(db_,
               "SELECT id, study_id, kind, result_json, created FROM calibrations WHERE kind = "
               "'contact_angle' AND json_valid(result_json) AND "
               "COALESCE(json_extract(result_json, '$.geometry'), 'sessile') = ? "
               "ORDER BY id DESC LIMIT 1");
  st.bind(1, geometry);
  return read_result("calibrations", "calibration_runs", "calibration_id", st);
}

std::int64_t Store::store_fit(const ResultRecord& r) {
  return store_result("fits", "fit_runs", "fit_id", r);
}

std::vector<ResultRecord> Store::fits() {
  Statement st(db_, "SELECT id, study_id, kind, result_json, created FROM fits ORDER BY id");
  std::vector<ResultRecord> out;
  while (auto r = read_result("fits", "fit_runs", "fit_id", st)) out.push_back(*r);
  return out;
}

Store open_store(const std::string& path) {
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  return Store(path);
}

}  // namespace dca::db
