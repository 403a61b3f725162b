// What a run returns: its termination reason, samples and a summary. A run that
// went unstable is a result with that reason, never an exit or a silent value.
#pragma once

#include <functional>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace dca::core {

enum class Termination {
  time_limit,
  steady,
  step_limit,
  unstable_nan,
  escaped_domain,
  penetration,
  density_error,
  dt_collapsed,
  refused  // the engine rejected the scene before the first step (e.g. dt above the CFL limit)
};

inline const char* to_string(Termination t) {
  switch (t) {
    case Termination::time_limit:
      return "time_limit";
    case Termination::steady:
      return "steady";
    case Termination::step_limit:
      return "step_limit";
    case Termination::unstable_nan:
      return "unstable_nan";
    case Termination::escaped_domain:
      return "escaped_domain";
    case Termination::penetration:
      return "penetration";
    case Termination::density_error:
      return "density_error";
    case Termination::dt_collapsed:
      return "dt_collapsed";
    case Termination::refused:
      return "refused";
  }
  return "unknown";
}
inline bool is_failure(Termination t) {
  return t == Termination::unstable_nan || t == Termination::escaped_domain ||
         t == Termination::penetration || t == Termination::density_error ||
         t == Termination::dt_collapsed || t == Termination::refused;
}

inline constexpr Termination kTerminations[] = {
    Termination::time_limit,    Termination::steady,         Termination::step_limit,
    Termination::unstable_nan,  Termination::escaped_domain, Termination::penetration,
    Termination::density_error, Termination::dt_collapsed,   Termination::refused};

// A termination from its stored name (the store keeps it as text); false for
// a name this dca does not know.
inline bool termination_from_name(const std::string& name, Termination& out) {
  for (Termination t : kTerminations)
    if (name == to_string(t)) return out = t, true;
  return false;
}
inline bool is_failure_name(const std::string& name) {
  Termination t{};
  return termination_from_name(name, t) && is_failure(t);
}

struct Sample {
  double t = 0;
  long step = 0;
  std::vector<std::pair<std::string, double>> values;
  double get(const std::string& key) const {
    for (const auto& [k, v] : values)
      if (k == key) return v;
    return std::numeric_limits<double>::quiet_NaN();
  }
};

struct RunResult {
  Termination reason = Termination::time_limit;
  std::string detail;
  long steps = 0;
  double t = 0;
  double wall_s = 0;
  std::size_t particles = 0;
  double neighbours_mean = 0;
  std::vector<Sample> samples;
  // Probe results (gamma, theta_d, ...) and the run's diagnostics (max_mach,
  // max_compression, min_dt, ...), whatever its termination.
  std::map<std::string, double> summary;
  std::vector<std::string> warnings;  // e.g. a wall thinner than the pair force's range
};

struct Progress {
  long steps;
  double t, t_max, wall_s, steps_per_s;
};
using ProgressFn = std::function<void(const Progress&)>;

}  // namespace dca::core
