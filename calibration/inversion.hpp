// Inversion for one model parameter (eta*, zeta) from a lab theta_d(Ca) curve:
// minimise the misfit between the lab angles and a model's over it in bounds, with NLopt: a global
// stage (DIRECT-L, Gablonsky & Kelley 2001) over the whole interval, then a local one (BOBYQA,
// Powell 2009) from its best point. The interval is where the misfit rises by one (chi^2 + 1 with
// the lab sigmas; scaled by the reduced chi^2 when the file gives none, with the misfit taken as at
// least 0.01 deg^2, a 0.1 deg rms residual, so that an exact match does not make it a point).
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

// Several parameters at once, and lab points of both directions: theta_d
// (degrees) the model predicts for a lab point (its Ca and direction) at the
// parameters x; NaN where it cannot.
using PointModel = std::function<double(const LabPoint& p, const std::vector<double>& x)>;

struct MultiInversionResult {
  std::vector<double> value, lo, hi;  // per parameter; lo, hi: its profile interval
  std::vector<bool> at_bound;         // the best value sits on a bound of its search
  double misfit = 0;
  int evaluations = 0;
  std::string method =
      "DIRECT-L (global) then BOBYQA (local), NLopt; intervals from the profile misfit (the "
      "other parameters re-optimised, BOBYQA)";
};

// The same procedure in the box [lo, hi]: each parameter's interval is where
// its profile (the misfit minimised over the others) rises by one in chi^2
// units, scaled by the reduced chi^2 with n - d degrees of freedom when the
// file gives no sigmas. Throws std::invalid_argument for an empty curve, bad
// bounds, or no more points than parameters.
MultiInversionResult invert_parameters(const std::vector<LabPoint>& lab, const PointModel& model,
                                       const std::vector<double>& lo,
                                       const std::vector<double>& hi);
double points_misfit(const std::vector<LabPoint>& lab, const PointModel& model,
                     const std::vector<double>& x);
// The profile: the misfit with x[k] held and the other parameters minimised
// in the box from x (BOBYQA), as the intervals use it.
double profile_misfit(const std::vector<LabPoint>& lab, const PointModel& model,
                      const std::vector<double>& lo, const std::vector<double>& hi,
                      std::vector<double> x, std::size_t k);

}  // namespace dca::calibration
