// A fresh path in the temp folder, removed (with SQLite's -wal/-shm files) at
// scope end.
#pragma once

#include <filesystem>
#include <random>
#include <string>

namespace dca::test {

struct TempPath {
  std::filesystem::path path;
  explicit TempPath(const std::string& ext = ".sqlite") {
    std::random_device rd;
    path = std::filesystem::temp_directory_path() /
           ("dca_test_" + std::to_string(rd()) + std::to_string(rd()) + ext);
  }
  ~TempPath() {
    std::error_code ec;
    for (const char* suffix : {"", "-wal", "-shm", "-journal"})
      std::filesystem::remove(path.string() + suffix, ec);
  }
  TempPath(const TempPath&) = delete;
  TempPath& operator=(const TempPath&) = delete;
  std::string str() const { return path.string(); }
};

}  // namespace dca::test
