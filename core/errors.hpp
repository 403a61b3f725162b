// Typed errors: library code throws these and never exits.
#pragma once

#include <stdexcept>
#include <string>

namespace dca::core {

// Bad scene input; `path` is the JSON pointer of the offending field.
class SceneError : public std::runtime_error {
 public:
  SceneError(std::string path, const std::string& what)
      : std::runtime_error(path.empty() ? what : path + ": " + what), path_(std::move(path)) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace dca::core
