// Inversion for eta* (or the slip length) from a lab curve, with a surrogate
// built from the power-law fits stored in the store (dca fit): ln A, B and
// theta_s interpolated linearly in eta* between the fitted eta*, theta_d =
// theta_s below each fit's Ca threshold (rate-independent), and
// cos theta_d = cos theta_s -+ A Ca^B above it (advancing / receding). The
// search stays inside the fitted eta* range; calibration/inversion does the
// optimisation.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "calibration/inversion.hpp"
#include "db/store.hpp"

namespace dca::studies {

struct FitNode {
  double eta_star = 0, A = 0, B = 0, theta_s = 0, ca_min = 0;
  bool normalised = false;
  std::int64_t fit_id = 0;
  double eta = 0, L0 = 0, area_over_L0 = 1;  // of the fitted runs, for Eq. 18
};

// The latest stored fit per eta* for a direction (of one study when given).
std::vector<FitNode> surrogate_nodes(db::Store& store, const std::string& direction,
                                     const std::optional<std::string>& study);
// theta_d (deg) of the surrogate; NaN outside the nodes' eta* range.
double surrogate_theta(const std::vector<FitNode>& nodes, double ca, double eta_star,
                       const std::string& direction);

}  // namespace dca::studies
