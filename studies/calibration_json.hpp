// Calibration results as JSON (the --out files and the store's calibrations
// rows hold the same object), and the values later steps read back from them:
// alpha1 for a target gamma, gamma at a given alpha1, alpha2 for a target angle.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "studies/contact_angle.hpp"
#include "studies/surface_tension.hpp"

namespace dca::studies {

nlohmann::json to_json(const SurfaceTensionResult& r);
nlohmann::json to_json(const ContactAngleResult& r);

// `where` names the source in errors (a file, or "the store's latest
// surface_tension calibration"). Each throws std::invalid_argument when the
// calibration lacks the value (no target was given, or it was not bracketed).
double alpha1_from_calibration(const nlohmann::json& j, const std::string& where);
double alpha2_from_calibration(const nlohmann::json& j, const std::string& where);
double theta_s_from_calibration(const nlohmann::json& j, const std::string& where);
// gamma interpolated between the calibrated points at alpha1; an error outside
// the calibrated range (no extrapolation of a curve that is not straight).
double gamma_from_calibration(const nlohmann::json& j, double alpha1, const std::string& where);

}  // namespace dca::studies
