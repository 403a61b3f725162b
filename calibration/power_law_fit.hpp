// The dynamic-angle power law of Bao et al. (Sec. 4, Figs. 7-9, 12):
//   |cos theta_d - cos theta_s| = A Ca^B                  (plain form)
//   |cos theta_d - cos theta_s| / (1 + cos theta_s) = A Ca^B   (normalised)
// fitted with Ceres. Points with Ca below a threshold, where the angle is
// rate-independent, are left out (the paper's treatment), and the threshold is
// reported.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace dca::calibration {

struct AnglePoint {
  double ca = 0;         // capillary number (> 0)
  double theta_d = 0;    // dynamic angle, degrees
  double theta_std = 0;  // its standard error, degrees (0: unknown)
};

enum class FitForm { plain, normalised };
// linear: residuals A Ca^B - y weighted by 1 / sigma_y, sigma_y = sin(theta_d)
//   sigma_theta (or unit weights when no point has an error): the error of a
//   measured angle is additive, and y near 0 (slow runs) cannot be logged.
// log: residuals ln(A Ca^B) - ln(y), unweighted (the paper's log-log plots);
//   points with y <= 0 are left out.
enum class FitSpace { linear, log };

struct PowerLawOptions {
  FitForm form = FitForm::plain;
  FitSpace space = FitSpace::linear;
  double theta_s = 0;    // quasi-static angle of the same direction, degrees
  double ca_min = 1e-4;  // points with Ca < ca_min are left out (rate-independent)
  double huber = 0;      // > 0: Huber loss with this scale (in residual units)
  // Added in quadrature to each point's theta_std (degrees): a run's standard
  // error counts only its own samples, not the run-to-run scatter.
  double sigma_floor = 0;
};

struct PowerLawFit {
  double A = 0, B = 0, A_stderr = 0, B_stderr = 0;
  double cov_AB = 0;
  double cor = 0;               // Pearson correlation of ln y and ln Ca over the fitted points
  double rms = 0;               // root-mean-square residual in the fit space
  std::size_t n = 0;            // points fitted
  std::size_t left_out = 0;     // below ca_min (or y <= 0 in log space)
  double ca_lo = 0, ca_hi = 0;  // the Ca range fitted
  double ca_min = 0, sigma_floor = 0;
  std::string form, space, termination;
};

// y of a point for the form: |cos theta_d - cos theta_s| (/ (1 + cos theta_s)).
double power_law_y(double theta_d_deg, double theta_s_deg, FitForm form);

// Throws std::invalid_argument for bad options, or fewer than 3 usable points.
PowerLawFit fit_power_law(const std::vector<AnglePoint>& points, const PowerLawOptions& opt);

}  // namespace dca::calibration
