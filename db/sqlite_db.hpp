// Thin RAII handles on SQLite: a database opened in WAL mode with a busy
// timeout, prepared statements, and transactions that roll back unless
// committed. Errors are DbError exceptions naming the file.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

struct sqlite3;
struct sqlite3_stmt;

namespace dca::db {

class DbError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Database;

class Statement {
 public:
  Statement(Database& db, const std::string& sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  // Parameters are 1-based, as in SQLite. NaN and infinities are stored as NULL
  // (SQLite has no NaN), so a missing measurement reads back as absent.
  Statement& bind(int k, double v);
  Statement& bind(int k, std::int64_t v);
  Statement& bind(int k, int v) { return bind(k, static_cast<std::int64_t>(v)); }
  Statement& bind(int k, const std::string& v);
  Statement& bind(int k, const char* v) { return bind(k, std::string(v)); }
  Statement& bind_null(int k);
  Statement& bind_blob(int k, const void* data, std::size_t bytes);
  Statement& bind(int k, const std::optional<double>& v) { return v ? bind(k, *v) : bind_null(k); }
  // True while a row is available; false when done.
  bool step();
  // Runs a statement that returns no rows, then resets it for reuse.
  void run();
  void reset();

  bool is_null(int col) const;
  double column_double(int col) const;  // NULL reads as NaN
  std::int64_t column_int(int col) const;
  std::string column_text(int col) const;
  std::string column_blob(int col) const;  // the bytes, as a string
  sqlite3_stmt* raw() { return st_; }

 private:
  Database& db_;
  sqlite3_stmt* st_ = nullptr;
};

class Database {
 public:
  // Opens or creates `path` in WAL mode with foreign keys on and a busy timeout
  // (another process holding the write lock is waited for, not an error);
  // throws DbError when it is not an SQLite database.
  // read_only: opens an existing file without writing to it (no journal-mode
  // change, no creation).
  explicit Database(const std::string& path, int busy_timeout_ms = 60000, bool read_only = false);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  void exec(const std::string& sql);
  int user_version();
  std::string journal_mode();
  std::int64_t last_insert_id() const;
  int changes() const;
  const std::string& path() const { return path_; }
  sqlite3* handle() { return db_; }
  [[noreturn]] void fail(const std::string& what) const;

 private:
  sqlite3* db_ = nullptr;
  std::string path_;
};

// BEGIN IMMEDIATE (takes the write lock up front, so two writers wait on the
// busy timeout instead of failing to upgrade a read lock); rolls back in the
// destructor unless commit() ran.
class Transaction {
 public:
  explicit Transaction(Database& db);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit();

 private:
  Database& db_;
  bool done_ = false;
};

}  // namespace dca::db
