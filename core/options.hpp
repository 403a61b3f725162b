// Enumerated scene options (string values such as /forces/pressure/wall):
// each option is one table next to its enum, and that table drives parsing,
// the scene's JSON output and `dca params`, so the three cannot disagree.
// The first value of a table is the option's default.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dca::core {

template <class E>
struct OptionValue {
  std::string_view name;
  E value;
  std::string_view description;
};

template <class E, std::size_t N>
struct EnumOption {
  std::string_view key;   // dotted scene path, e.g. "forces.pressure.wall"
  std::string_view noun;  // for errors: "unknown <noun> 'x'; allowed: ..."
  std::string_view description;
  std::array<OptionValue<E>, N> values;

  std::optional<E> find(std::string_view name) const {
    for (const auto& v : values)
      if (v.name == name) return v.value;
    return std::nullopt;
  }
  // Every enum value has a row (tests/test_options.cpp checks each table).
  std::string_view name_of(E e) const {
    for (const auto& v : values)
      if (v.value == e) return v.name;
    return values[0].name;
  }
  E default_value() const { return values[0].value; }
  std::string allowed() const {
    std::string s;
    for (const auto& v : values) s += (s.empty() ? "" : ", ") + std::string(v.name);
    return s;
  }
};

// An option's table without its enum type, for listings (`dca params`).
struct OptionInfo {
  std::string key, description, default_name;
  std::vector<std::pair<std::string, std::string>> values;  // name, description
};

template <class E, std::size_t N>
OptionInfo describe(const EnumOption<E, N>& o) {
  OptionInfo info{
      std::string(o.key), std::string(o.description), std::string(o.values[0].name), {}};
  for (const auto& v : o.values) info.values.emplace_back(v.name, v.description);
  return info;
}

// Every enumerated option a scene has (core/scene_options.cpp): one entry per table.
const std::vector<OptionInfo>& scene_options();

}  // namespace dca::core
