// Thin RAII handle on an SQLite database: open (WAL), execute, errors as
// exceptions. The store's schema and migrations build on it (study-manager issue).
#pragma once

#include <stdexcept>
#include <string>

struct sqlite3;

namespace dca::db {

class DbError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Database {
 public:
  // Opens or creates `path`; throws DbError when it is not an SQLite database.
  explicit Database(const std::string& path);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  void exec(const std::string& sql);
  int user_version();
  std::string journal_mode();

 private:
  sqlite3* db_ = nullptr;
  std::string path_;
};

}  // namespace dca::db
