// Inversion for one model parameter (eta*, zeta) from a lab theta_d(Ca) curve:
// minimise the misfit between the lab angles and a model's over it in bounds, with NLopt: a global
// stage (DIRECT-L, Gablonsky & Kelley 2001) over the whole interval, then a local one (BOBYQA,
// Powell 2009) from its best point. The interval is where the misfit rises by one (chi^2 + 1 with
// the lab sigmas; scaled by the reduced chi^2 when the file gives none).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "calibration/lab_curve.hpp"

namespace dca::calibration {

// theta_d (degrees) the model predicts at (Ca, x); NaN where it cannot.
using CurveModel = std::function<double(double ca, double x)>;

struct InversionResult {
  double value = 0, misfit = 0;  // misfit: sum of squared weighted residuals / n
  double lo = 0, hi = 0;         // interval (misfit + 1 in chi^2 units)
  bool at_bound = false;         // the best value sits on a bound of the search
  int evaluations = 0;
  std::string method = "DIRECT-L (global) then BOBYQA (local), NLopt";
};

// Throws std::invalid_argument for an empty curve or bad bounds.
InversionResult invert_parameter(const std::vector<LabPoint>& lab, const CurveModel& model,
                                 double value_lo, double value_hi);
// The misfit of a model at one value (what the optimiser minimises).
double curve_misfit(const std::vector<LabPoint>& lab, const CurveModel& model, double x);

}  // namespace dca::calibration
