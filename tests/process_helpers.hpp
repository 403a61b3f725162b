// Helpers for tests that start dca as a child process and read its store.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "db/sqlite_db.hpp"
#include "db/store.hpp"

namespace dca::test {

inline void write_file(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
}

// A child running `args` (argv[0] a path), with one environment variable
// set where env_key is given, and its stdout and stderr in the file `log`
// where one is given.
inline pid_t spawn_child(const std::vector<std::string>& args, const char* env_key,
                         const char* env_value, const char* log) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (env_key) setenv(env_key, env_value, 1);
    if (log) {
      const int fd = open(log, O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) dup2(fd, STDOUT_FILENO), dup2(fd, STDERR_FILENO);
    }
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

inline pid_t spawn(const std::vector<std::string>& args, const char* env_key = nullptr,
                   const char* env_value = nullptr) {
  return spawn_child(args, env_key, env_value, nullptr);
}

// The same with stdout and stderr going to the file `log`.
inline pid_t spawn_logged(const std::vector<std::string>& args, const std::string& log,
                          const char* env_key = nullptr, const char* env_value = nullptr) {
  return spawn_child(args, env_key, env_value, log.c_str());
}

inline std::string read_text(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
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

// Everything a run's results are, by hash: the record without its timings,
// and every sample and the snapshot as stored (text of the exact values).
inline std::map<std::string, std::string> results_by_hash(const std::string& path) {
  dca::db::Database db(path, 1000, true);
  std::map<std::string, std::string> out;
  dca::db::Statement runs(db,
                          "SELECT id, hash, termination, detail, steps, t_end, particles, "
                          "summary_json, warnings_json FROM runs");
  while (runs.step()) {
    std::ostringstream s;
    s.precision(17);
    const std::int64_t id = runs.column_int(0);
    for (int c = 2; c <= 8; ++c) s << runs.column_text(c) << '|';
    dca::db::Statement smp(db,
                           "SELECT seq, t, step, theta_mean, ca, gamma, data_json FROM samples "
                           "WHERE run_id = ? ORDER BY seq");
    smp.bind(1, id);
    while (smp.step()) {
      s << '\n' << smp.column_int(0) << ' ' << smp.column_double(1) << ' ' << smp.column_int(2);
      for (int c = 3; c <= 5; ++c) s << ' ' << smp.column_double(c);
      s << ' ' << smp.column_text(6);
    }
    dca::db::Statement snap(db,
                            "SELECT t, n, hex(x), hex(y), hex(phase) FROM snapshots "
                            "WHERE run_id = ?");
    snap.bind(1, id);
    if (snap.step())
      s << "\nsnapshot " << snap.column_double(0) << ' ' << snap.column_int(1) << ' '
        << snap.column_text(2) << snap.column_text(3) << snap.column_text(4);
    out[runs.column_text(1)] = s.str();
  }
  return out;
}

}  // namespace dca::test
