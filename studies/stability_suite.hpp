// The hard-case stability suite (`dca selftest --hard`): scenes pushed to the
// edges of what the model is used for, each run for a short time and held to
// a stated expectation. A case passes when the engine either finishes with
// finite, bounded results or stops with a diagnosed reason, as expected; a
// silent garbage result (finite but unflagged where a flag is due) fails it.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace dca::studies {

// finite: ends without a failure, every measured angle in [0, 180] deg and
// gamma finite; diagnosed: a failure termination with its detail;
// finite_or_diagnosed: either; warned: finite with a warning containing
// `expect_text`; refused: the scene is rejected before the first step with an
// error naming `expect_text` (a JSON path).
enum class Expect { finite, diagnosed, finite_or_diagnosed, warned, refused };
const char* to_string(Expect e);

struct HardCase {
  std::string name, what;  // what: the hard condition, in words
  std::string scene;       // file in the scenes directory
  // JSON merge patches applied in order (null deletes a key; kept apart
  // because merging two patches drops the nulls of the second).
  std::vector<nlohmann::json> patches;
  Expect expect = Expect::finite_or_diagnosed;
  std::string expect_text;
  // > 0: a fixed dt of this many times the scene's CFL limit at t = 0.
  double dt_factor = 0;
  bool quick = false;  // part of --quick (the CI-sized subset: seconds, not minutes)
};

// The cases of issue 9, part 1 (studies/stability_suite.cpp says why each).
std::vector<HardCase> hard_cases();

struct HardOutcome {
  std::string name, what, expect, outcome;  // outcome: finite, diagnosed, warned, refused
  bool ok = false;
  std::string termination, detail, measured;  // measured: the scene's main result, in words
  std::vector<std::string> warnings;
  long steps = 0;
  std::size_t particles = 0;
  double t = 0, wall_s = 0;
  nlohmann::json diagnostics;  // max_mach, max_compression, min_dt, ...
};

struct HardOptions {
  std::string scenes_dir;         // where the cases' scene files are
  std::vector<std::string> only;  // case names (empty: all)
  bool quick = false;             // only the cases marked quick
  double time_scale = 1.0;        // multiplies each case's simulated time
  unsigned threads = 0;
};
using HardProgress = std::function<void(const HardCase&, std::size_t index, std::size_t total)>;

// Runs the cases one after another; a case that throws anything other than the
// expected refusal is an outcome "error", never an escape.
std::vector<HardOutcome> run_hard_cases(const HardOptions& opt, const HardProgress& progress = {});
nlohmann::json to_json(const HardOutcome& o);

}  // namespace dca::studies
