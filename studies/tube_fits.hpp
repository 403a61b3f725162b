// Power-law fits of stored capillary-tube runs: the runs of a study (or the
// whole store) grouped by their fit levers (eta*, contact-line friction zeta,
// a Navier wall's slip length, the pinning window) and direction, |cos theta_d - cos theta_s| =
// A Ca^B fitted per group (calibration/power_law_fit), each fit stored in the
// store's fits table linked to its runs.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "calibration/power_law_fit.hpp"
#include "db/store.hpp"

namespace dca::studies {

struct TubeFitOptions {
  std::optional<std::string> study;                           // by name; all tube runs when empty
  std::optional<double> eta_star;                             // only this eta* (Pa s)
  std::optional<double> theta_s_advancing, theta_s_receding;  // degrees; else the slowest run
  calibration::PowerLawOptions fit;                           // theta_s is set per group
};

struct TubeFit {
  double eta_star = 0, zeta = 0;  // the paper's interfacial viscosity, the contact-line friction
  // The other levers the group's scenes share: slip_length (a Navier wall's,
  // m), theta_r and theta_a (forces.contact_line_pinning, degrees); only those
  // the scenes have.
  std::map<std::string, double> levers;
  std::string direction;
  double theta_s = 0;
  std::string theta_s_source;  // "given" or "slowest run (Ca = ...)"
  calibration::PowerLawFit fit;
  std::optional<double> paper_B;  // Bao et al.: eta* = 0.003 gives 0.531 / 0.406
  std::vector<std::int64_t> run_ids;
  std::int64_t fit_id = 0;
  std::string error;  // a group that could not be fitted (too few points, ...)
  // Runs of this group left out: failed (unstable) runs with their
  // termination, and finished runs without a theta_d (no stable samples).
  std::vector<std::pair<std::int64_t, std::string>> skipped_failed;
  std::vector<std::int64_t> skipped_unmeasured;
};

// A tube scene's fit levers: eta_star and zeta always (0 without their force),
// slip_length with a Navier wall, theta_r and theta_a with pinning.
std::map<std::string, double> fit_levers(const nlohmann::json& scene);

// Fits and stores every group; failed runs are never fitted, and each fit
// lists the runs it left out. Throws std::invalid_argument when the study is
// unknown or holds no tube runs with an angle.
std::vector<TubeFit> fit_tube_runs(db::Store& store, const TubeFitOptions& opt);
nlohmann::json to_json(const TubeFit& f);

}  // namespace dca::studies
