// Short names for the scene parameters a sweep turns most, shared by
// `--set NAME=VALUE` and study specs (set, vary, linked), so that a name that
// works in one works in the other.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace dca::core {

struct Alias {
  std::string_view name;  // short name
  std::string_view path;  // dotted scene path it stands for
};

const std::vector<Alias>& scene_aliases();

// The dotted scene path for a short name; any other key is returned unchanged.
std::string expand_alias(const std::string& key);

}  // namespace dca::core
