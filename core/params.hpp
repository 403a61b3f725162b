// Each model declares its numeric parameters once, in a table of ParamSpec: the
// table sets defaults, drives JSON parsing and validation, documents units and
// is what a run record stores.
#pragma once

#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <string_view>

namespace dca::core {

template <class T>
struct ParamSpec {
  std::string_view name;
  std::string_view unit;
  double def;
  double lo;
  double hi;
  bool lo_open;  // true: value must be > lo (e.g. h > 0)
  bool integer;
  std::string_view description;
  double T::*field;

  bool admits(double x) const {
    if (!std::isfinite(x)) return false;
    if (lo_open ? !(x > lo) : !(x >= lo)) return false;
    if (x > hi) return false;
    if (integer && std::floor(x) != x) return false;
    return true;
  }
  std::string range_text() const {
    auto fmt = [](double v) {
      if (v == std::numeric_limits<double>::infinity()) return std::string("inf");
      char buf[32];
      std::snprintf(buf, sizeof buf, "%g", v);
      return std::string(buf);
    };
    return std::string(lo_open ? "(" : "[") + fmt(lo) + ", " + fmt(hi) + "]" +
           (integer ? " (integer)" : "");
  }
};

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// A T whose parameters all hold their declared defaults.
template <class T>
T with_defaults() {
  T t{};
  for (const auto& s : T::kParams) t.*(s.field) = s.def;
  return t;
}

}  // namespace dca::core
