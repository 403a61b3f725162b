#include "db/sqlite_db.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <string>
#include <thread>

namespace dca::db {

namespace {

// Switching a new file to WAL takes its write lock without SQLite's busy handler,
// so a second process opening the same new file at that moment gets SQLITE_BUSY
// at once whatever the busy timeout (4 processes opening fresh files together:
// 11 failures in 800 openings before this loop). Retried here up to the timeout.
std::string switch_to_wal(sqlite3* db, int busy_timeout_ms) {
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::milliseconds(busy_timeout_ms);
  for (;;) {
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(db, "PRAGMA journal_mode=WAL;", -1, &st, nullptr) != SQLITE_OK)
      throw DbError(std::string("cannot prepare PRAGMA journal_mode: ") + sqlite3_errmsg(db));
    const int rc = sqlite3_step(st);
    if (rc == SQLITE_ROW) {
      const unsigned char* t = sqlite3_column_text(st, 0);
      std::string mode = t ? reinterpret_cast<const char*>(t) : "";
      sqlite3_finalize(st);
      return mode;
    }
    std::string msg = sqlite3_errmsg(db);
    sqlite3_finalize(st);
    if ((rc & 0xff) != SQLITE_BUSY && (rc & 0xff) != SQLITE_LOCKED)
      throw DbError("PRAGMA journal_mode=WAL: " + msg);
    if (std::chrono::steady_clock::now() >= deadline)
      throw DbError("PRAGMA journal_mode=WAL: " + msg + " (still after " +
                    std::to_string(busy_timeout_ms) + " ms)");
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

}  // namespace

Database::Database(const std::string& path, int busy_timeout_ms, bool read_only) : path_(path) {
  const int flags = read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
  if (sqlite3_open_v2(path.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw DbError("cannot open database '" + path + "': " + msg);
  }
  sqlite3_busy_timeout(db_, busy_timeout_ms);
  try {
    // Reading the schema is the first access that fails on a non-SQLite file.
    exec("PRAGMA schema_version;");
    if (read_only) return;
    // Some file systems (network mounts) cannot hold a WAL; the store's
    // guarantees for concurrent processes need one, so say so instead.
    std::string mode;
    try {
      mode = switch_to_wal(db_, busy_timeout_ms);
    } catch (const DbError& e) {
      throw DbError("database '" + path + "': " + e.what());
    }
    if (mode != "wal")
      throw DbError("database '" + path + "': cannot use WAL journal mode here (got '" + mode +
                    "'); put the store on a local file system");
    // NORMAL in WAL mode: a committed run survives a killed process (only a
    // power loss can drop the last transactions), at a fraction of FULL's fsyncs.
    exec("PRAGMA synchronous=NORMAL;");
    exec("PRAGMA foreign_keys=ON;");
    // Fault injection for the full-disk test: DCA_FAULT_STORE_MAX_PAGES=N lets
    // the file grow to N pages (SQLite then answers SQLITE_FULL, as on a full
    // disk).
    if (const char* n = std::getenv("DCA_FAULT_STORE_MAX_PAGES"))
      exec("PRAGMA max_page_count=" + std::to_string(std::max(1L, std::atol(n))) + ";");
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

Database::~Database() {
  sqlite3_close(db_);
}

namespace {

// What a user can do about a store that cannot be written.
std::string remedy(sqlite3* db) {
  switch (sqlite3_errcode(db)) {
    case SQLITE_FULL:
      return " (the store cannot grow: free space on its file system; every run stored before "
             "is intact and a rerun of the same command reuses it)";
    case SQLITE_READONLY:
    case SQLITE_CANTOPEN:
    case SQLITE_PERM:
      return " (the store or its folder is not writable here)";
    case SQLITE_IOERR:
      return " (an I/O error: the disk may be full or failing; every run stored before is intact)";
  }
  return "";
}

}  // namespace

void Database::fail(const std::string& what) const {
  throw DbError("database '" + path_ + "': " + what + ": " + sqlite3_errmsg(db_) + remedy(db_));
}

void Database::exec(const std::string& sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : sqlite3_errmsg(db_);
    sqlite3_free(err);
    throw DbError("database '" + path_ + "': " + msg + remedy(db_));
  }
}

std::int64_t Database::last_insert_id() const {
  return sqlite3_last_insert_rowid(db_);
}
int Database::changes() const {
  return sqlite3_changes(db_);
}

int Database::user_version() {
  Statement st(*this, "PRAGMA user_version;");
  return st.step() ? static_cast<int>(st.column_int(0)) : 0;
}
std::string Database::journal_mode() {
  Statement st(*this, "PRAGMA journal_mode;");
  return st.step() ? st.column_text(0) : "";
}

Statement::Statement(Database& db, const std::string& sql) : db_(db) {
  if (sqlite3_prepare_v2(db.handle(), sql.c_str(), -1, &st_, nullptr) != SQLITE_OK)
    db.fail("cannot prepare '" + sql.substr(0, 60) + "'");
}
Statement::~Statement() {
  sqlite3_finalize(st_);
}

Statement& Statement::bind(int k, double v) {
  const int rc = std::isfinite(v) ? sqlite3_bind_double(st_, k, v) : sqlite3_bind_null(st_, k);
  if (rc != SQLITE_OK) db_.fail("bind");
  return *this;
}
Statement& Statement::bind(int k, std::int64_t v) {
  if (sqlite3_bind_int64(st_, k, v) != SQLITE_OK) db_.fail("bind");
  return *this;
}
Statement& Statement::bind(int k, const std::string& v) {
  if (sqlite3_bind_text(st_, k, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT) !=
      SQLITE_OK)
    db_.fail("bind");
  return *this;
}
Statement& Statement::bind_blob(int k, const void* data, std::size_t bytes) {
  // A zero-length blob must not bind as NULL (the columns are NOT NULL).
  static const char empty = 0;
  if (sqlite3_bind_blob64(st_, k, bytes ? data : &empty, bytes, SQLITE_TRANSIENT) != SQLITE_OK)
    db_.fail("bind");
  return *this;
}
Statement& Statement::bind_null(int k) {
  if (sqlite3_bind_null(st_, k) != SQLITE_OK) db_.fail("bind");
  return *this;
}

bool Statement::step() {
  const int rc = sqlite3_step(st_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  db_.fail("step");
}
void Statement::run() {
  while (step()) {
  }
  reset();
}
void Statement::reset() {
  sqlite3_reset(st_);
  sqlite3_clear_bindings(st_);
}

bool Statement::is_null(int col) const {
  return sqlite3_column_type(st_, col) == SQLITE_NULL;
}
double Statement::column_double(int col) const {
  return is_null(col) ? std::nan("") : sqlite3_column_double(st_, col);
}
std::int64_t Statement::column_int(int col) const {
  return sqlite3_column_int64(st_, col);
}
std::string Statement::column_blob(int col) const {
  const void* b = sqlite3_column_blob(st_, col);
  const int n = sqlite3_column_bytes(st_, col);
  return b ? std::string(static_cast<const char*>(b), static_cast<std::size_t>(n)) : std::string();
}
std::string Statement::column_text(int col) const {
  const unsigned char* t = sqlite3_column_text(st_, col);
  return t ? reinterpret_cast<const char*>(t) : "";
}

Transaction::Transaction(Database& db) : db_(db) {
  db_.exec("BEGIN IMMEDIATE;");
}
Transaction::~Transaction() {
  if (!done_) {
    try {
      db_.exec("ROLLBACK;");
    } catch (...) {
    }
  }
}
void Transaction::commit() {
  db_.exec("COMMIT;");
  done_ = true;
}

}  // namespace dca::db
