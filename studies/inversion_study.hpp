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
#include <utility>
#include <vector>

#include "db/store.hpp"
#include "studies/eta_star_inversion.hpp"
#include "studies/study.hpp"

namespace dca::studies {

struct InversionRequest {
  std::string target;                   // lab CSV: ca (or speed), theta_d, [direction], [sigma]
  std::optional<double> eta, gamma;     // for a speed column
  std::string study;                    // only this study's fits; "": every fit
  std::string direction = "advancing";  // or receding; "both": the lab's rows of each
  std::string param = "eta_star";       // or "zeta"
  // Several levers at once (studies/multi_inversion.hpp): zeta, slip_length,
  // theta_r, theta_a, eta_star; also taken for one lever that is not eta_star
  // or zeta, or with direction "both". Empty: param alone.
  std::vector<std::string> params;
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
  nlohmann::json result;       // what dca invert --json prints, with the stored fit_id
  RefinedInversion refined;    // the one-lever procedure's (empty for a grid inversion)
  bool grid = false;           // the grid procedure ran: result holds everything
  std::size_t lab_points = 0;  // rows in the lab's direction
  double slip_length = 0;      // at the best eta*, Eq. 18 (NaN where it has none, and for zeta)
};

// Shared by the one-lever and the grid procedures. The --verify spec with the
// levers (scene path, value) set and one direction, named after its role.
StudySpec sweep_spec(const std::string& verify,
                     const std::vector<std::pair<std::string, double>>& set,
                     const std::string& direction, const std::string& role);
// The one power-law fit of a sweep's study, with theta_s given and the form and
// options of `like` (a stored fit); nullopt with `error` set.
std::optional<FitNode> fit_sweep(db::Store& store, const std::string& study, double theta_s,
                                 const FitNode& like, std::string& error);
// The lab's rows: those of the request's direction (rows without a direction
// column take it), or with "both" every row, each of which must name its own.
std::vector<calibration::LabPoint> lab_points(const InversionRequest& req);
// The lab's Ca range against the fits' common one: refused (std::invalid_argument)
// when they do not overlap, flagged "extrapolated" when the lab reaches beyond.
nlohmann::json ca_coverage(const std::vector<calibration::LabPoint>& use, double fit_lo,
                           double fit_hi);
// Stores an inversion's record (fits table, kind "inversion"; with the study's
// id when it names one) linked to the runs of the fits it used.
std::int64_t store_inversion_record(db::Store& store, const std::string& study,
                                    const nlohmann::json& record,
                                    const std::vector<std::int64_t>& fit_ids);
// The grid procedure (studies/multi_inversion_study.cpp).
InversionOutcome invert_lab_curve_grid(db::Store& store, const InversionRequest& req,
                                       const InversionWatch& watch);

// The request's levers (params, else param), direction, refine and verify,
// and that the store `db_path` exists: std::invalid_argument naming the flag
// (dca invert's) and what it allows. dca invert and the Python module call it
// before opening the store.
void check_request(const InversionRequest& req, const std::string& db_path);

// Throws std::invalid_argument naming the flag or file at fault (a bad lab
// row, too few fits in the store, a --verify that is not a sweep spec).
InversionOutcome invert_lab_curve(db::Store& store, const InversionRequest& req,
                                  const InversionWatch& watch = {});

}  // namespace dca::studies
