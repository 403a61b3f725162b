// Typed reading of scene JSON fields, shared by the scene parser: numbers,
// strings and arrays with their JSON path in every error, objects filled from a
// model's ParamSpec table, and unknown keys rejected with a "did you mean".
#pragma once

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "core/errors.hpp"
#include "core/options.hpp"
#include "core/params.hpp"

namespace dca::core::json_fields {

using nlohmann::json;

inline std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] != b[j - 1])});
      diag = up;
    }
  }
  return row[b.size()];
}

[[noreturn]] inline void unknown_key(const std::string& path, const std::string& key,
                                     const std::vector<std::string>& known) {
  std::string best;
  std::size_t best_d = 1000;
  for (const auto& k : known) {
    const std::size_t d = edit_distance(key, k);
    if (d < best_d) best_d = d, best = k;
  }
  std::string msg = "unknown key '" + key + "'";
  if (!best.empty() && best_d <= std::max<std::size_t>(2, key.size() / 3))
    msg += " (did you mean '" + best + "'?)";
  msg += "; known keys:";
  for (const auto& k : known) msg += " " + k;
  throw SceneError(path + "/" + key, msg);
}

inline void require_object(const json& j, const std::string& path) {
  if (!j.is_object())
    throw SceneError(path.empty() ? "/" : path,
                     std::string("expected an object, got ") + j.type_name());
}

inline double number_at(const json& v, const std::string& path) {
  if (!v.is_number())
    throw SceneError(path, std::string("expected a number, got ") + v.type_name());
  const double x = v.get<double>();
  if (!std::isfinite(x)) throw SceneError(path, "value is not finite");
  return x;
}

// Fills a T from its declared table: defaults, then the object's members, each
// range-checked. Keys in `extra` are allowed and left to the caller.
template <class T>
T parse_params(const json& j, const std::string& path, const std::vector<std::string>& extra = {}) {
  require_object(j, path);
  T t = with_defaults<T>();
  std::vector<std::string> known(extra);
  for (const auto& s : T::kParams) known.emplace_back(s.name);
  if constexpr (T::kParams.empty()) {  // (GCC's -Wnonnull sees end() of an empty array used)
    for (auto it = j.begin(); it != j.end(); ++it)
      if (std::find(extra.begin(), extra.end(), it.key()) == extra.end())
        unknown_key(path, it.key(), known);
  } else {
    for (auto it = j.begin(); it != j.end(); ++it) {
      const auto spec = std::find_if(T::kParams.begin(), T::kParams.end(),
                                     [&](const auto& s) { return s.name == it.key(); });
      if (spec == T::kParams.end()) {
        if (std::find(extra.begin(), extra.end(), it.key()) != extra.end()) continue;
        unknown_key(path, it.key(), known);
      }
      const std::string p = path + "/" + it.key();
      const double x = number_at(it.value(), p);
      if (!spec->admits(x)) {
        std::ostringstream msg;
        msg << "value " << x << " is out of range; allowed " << spec->range_text() << " "
            << spec->unit << " (" << spec->description << ")";
        throw SceneError(p, msg.str());
      }
      t.*(spec->field) = x;
    }
  }
  return t;
}

template <class T>
json params_to_json(const T& t) {
  json j = json::object();
  for (const auto& s : T::kParams) j[std::string(s.name)] = t.*(s.field);
  return j;
}

inline void check_keys(const json& j, const std::string& path,
                       const std::vector<std::string>& known) {
  require_object(j, path);
  for (auto it = j.begin(); it != j.end(); ++it)
    if (std::find(known.begin(), known.end(), it.key()) == known.end())
      unknown_key(path, it.key(), known);
}

inline std::string string_at(const json& v, const std::string& path) {
  if (!v.is_string())
    throw SceneError(path, std::string("expected a string, got ") + v.type_name());
  return v.get<std::string>();
}

// The value of an enumerated option; an unknown name lists the allowed ones.
template <class E, std::size_t N>
E enum_at(const json& v, const std::string& path, const EnumOption<E, N>& option) {
  const std::string name = string_at(v, path);
  if (const auto e = option.find(name)) return *e;
  throw SceneError(path, "unknown " + std::string(option.noun) + " '" + name +
                             "'; allowed: " + option.allowed());
}

template <class A>
A array_at(const json& v, const std::string& path, int dim, bool integer, double lo, double hi) {
  if (!v.is_array() || static_cast<int>(v.size()) != dim)
    throw SceneError(path, "expected an array of " + std::to_string(dim) + " numbers");
  A a{};
  for (int d = 0; d < dim; ++d) {
    const std::string p = path + "/" + std::to_string(d);
    const double x = number_at(v[d], p);
    if ((integer && std::floor(x) != x) || x < lo || x > hi) {
      std::ostringstream msg;
      msg << "value " << x << " is out of range; allowed [" << lo << ", " << hi << "]"
          << (integer ? " (integer)" : "");
      throw SceneError(p, msg.str());
    }
    a[d] = static_cast<typename A::value_type>(x);
  }
  return a;
}

}  // namespace dca::core::json_fields
