// The alpha1 -> gamma calibration (Bao et al., Sec. 3.1, Fig. 3b): the free
// droplet for a list of alpha1, gamma from Young-Laplace, a linear fit
// gamma = k alpha1 + b, and the alpha1 that gives a target gamma.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "calibration/linear_fit.hpp"
#include "core/run_result.hpp"
#include "core/scene.hpp"
#include "studies/study_progress.hpp"

namespace dca::studies {

// The paper's range: 7 values from 2.0e-5 to 5.5e-4 J (evenly spaced).
std::vector<double> paper_alpha1_values();

struct SurfaceTensionPoint {
  double alpha1 = 0, gamma = 0, gamma_std = 0, radius = 0, pressure_bulk = 0, shape_error = 0;
  double wall_s = 0, t = 0;
  long steps = 0;
  std::string termination;
};

struct SurfaceTensionResult {
  std::string scene;
  std::vector<SurfaceTensionPoint> points;
  calibration::LinearFit fit;
  std::optional<double> target_gamma;
  std::optional<double> alpha1_for_target;  // from the linear fit
  std::optional<double>
      alpha1_for_target_interp;  // between measured points (monotone), if bracketed
  double wall_s = 0;
};

// Runs the calibration without a store (studies/calibration_study.cpp: the
// runs of a calibration study, run by the study runner, base.threads per run,
// 0 = choose). Throws std::invalid_argument for an empty or non-positive
// alpha1 list, and std::runtime_error when fewer than two runs give a usable
// gamma.
SurfaceTensionResult calibrate_surface_tension(const core::Scene& base,
                                               const std::vector<double>& alpha1,
                                               std::optional<double> target_gamma,
                                               const StudyProgressFn& progress = {});

// One point from a finished run (gamma NaN when the run failed or measured none).
SurfaceTensionPoint surface_tension_point(double alpha1, const core::RunResult& r);
// The line through the points with a gamma, and the alpha1 for the target.
SurfaceTensionResult fit_surface_tension(const std::string& scene,
                                         std::vector<SurfaceTensionPoint> points,
                                         std::optional<double> target_gamma);

}  // namespace dca::studies
