// Helpers for tests that start dca as a child process and read its store.
#pragma once

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "db/sqlite_db.hpp"
#include "db/store.hpp"

namespace dca::test {

inline void write_file(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
}

inline pid_t spawn(const std::vector<std::string>& args, const char* env_key = nullptr,
                   const char* env_value = nullptr) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (env_key) setenv(env_key, env_value, 1);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

inline int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

inline std::int64_t scalar(dca::db::Store& s, const std::string& sql) {
  dca::db::Statement st(s.database(), sql);
  return st.step() ? st.column_int(0) : -1;
}

// Stored runs, read without migrating or locking (the child owns the store).
inline std::int64_t stored_runs(const std::string& path) {
  if (!std::filesystem::exists(path)) return 0;
  try {
    dca::db::Database db(path, 1000, true);
    dca::db::Statement st(db, "SELECT count(*) FROM runs");
    return st.step() ? st.column_int(0) : 0;
  } catch (const dca::db::DbError&) {
    return 0;  // not created or migrated yet
  }
}

inline std::string integrity(dca::db::Store& s) {
  dca::db::Statement st(s.database(), "PRAGMA integrity_check;");
  return st.step() ? st.column_text(0) : "";
}

}  // namespace dca::test
