// dca invert's procedure: the eta* (or contact-line friction zeta) whose
// predicted theta_d(Ca) best matches a lab curve, from the store's power-law
// fits (the surrogate, studies/eta_star_inversion.hpp), refined by simulated
// sweeps at new values and checked by a sweep at the best one. Each sweep is
// the --verify spec at one value and direction, run as a study through run_study (so stored runs
// are reused) and fitted like the stored fits. The result is stored in the
// fits table (kind "inversion") with what a report draws.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "db/store.hpp"
#include "studies/eta_star_inversion.hpp"
#include "studies/study.hpp"

namespace dca::studies {

struct InversionRequest {
  std::string target;                // lab CSV: ca (or speed), theta_d, [direction], [sigma]
  std::optional<double> eta, gamma;  // for a speed column
  std::string study;                 // only this study's fits; "": every fit
  std::string direction = "advancing";
  std::string param = "eta_star";   // or "zeta"
  std::string verify;               // sweep spec over Ca; "": no simulation
  int refine = 0;                   // new values simulated at most (needs verify)
  std::optional<double> value_max;  // the largest value refinement may simulate (Pa s)
  int threads = 0;                  // per run of a sweep; 0 = choose
};

// How a caller follows the sweeps: a line before each, each study's progress
// and its end.
struct InversionWatch {
  std::function<void(const std::string&)> note;
  std::function<StudyProgressFn(const StudySpec&)> progress_for;
  std::function<void(const StudyOutcome&)> study_done;
};

struct InversionOutcome {
  nlohmann::json result;  // what dca invert --json prints, with the stored fit_id
  RefinedInversion refined;
  std::size_t lab_points = 0;  // rows in the lab's direction
  double slip_length = 0;      // at the best eta*, Eq. 18 (NaN where it has none, and for zeta)
};

// Throws std::invalid_argument naming the flag or file at fault (a bad lab
// row, too few fits in the store, a --verify that is not a sweep spec).
InversionOutcome invert_lab_curve(db::Store& store, const InversionRequest& req,
                                  const InversionWatch& watch = {});

}  // namespace dca::studies
