// Inversion for one model parameter (the paper's eta*, or the contact-line
// friction zeta) from a lab curve, with a surrogate
// built from the power-law fits stored in the store (dca fit): ln A, B and
// theta_s interpolated in the parameter between the fitted values (linearly between two,
// monotone cubic through more), theta_d =
// theta_s below each fit's Ca threshold (rate-independent), and
// cos theta_d = cos theta_s -+ A Ca^B above it (advancing / receding). The
// search stays inside the fitted eta* range; calibration/inversion does the
// optimisation. refine_inversion adds simulated eta* to the surrogate where
// it is uncertain (the best eta* lies between two simulated ones) or outside
// its data (the best eta* sits on the highest or lowest simulated one, inside
// the allowed bounds), until a simulation confirms the surrogate's prediction.
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "calibration/inversion.hpp"
#include "calibration/power_law_fit.hpp"
#include "db/store.hpp"

namespace dca::studies {

// The levers a power-law fit records (studies/tube_fits.hpp, fit_levers):
// eta_star and zeta always, the others where the fitted scenes had them.
inline constexpr const char* kFitLevers[] = {"eta_star", "zeta", "slip_length", "theta_r",
                                             "theta_a"};

struct FitNode {
  double value = 0;  // the inverted parameter's value at this fit (Pa s)
  double A = 0, B = 0, theta_s = 0, ca_min = 0;
  bool normalised = false;
  std::int64_t fit_id = 0;
  double eta_star = 0, zeta = 0;             // both, as the fitted runs had them
  std::map<std::string, double> levers{};    // every lever the fit records (kFitLevers)
  double ca_lo = 0, ca_hi = 0;               // the fitted runs' Ca range (0: not recorded)
  double eta = 0, L0 = 0, area_over_L0 = 1;  // of the fitted runs, for Eq. 18
  calibration::PowerLawOptions options{};    // the fit's, so new fits can match it
  std::string study{};                       // the study the fit was made from
};

// The parameter an inversion searches: its name in fits and results, the
// scene path a sweep varies, how messages write it.
struct InvertParam {
  std::string name;   // "eta_star" or "zeta"
  std::string path;   // its scene path (the short name expanded)
  std::string label;  // "eta*", "zeta"
  std::string other;  // the other one, which the nodes must share
  double of(const FitNode& n) const { return name == "zeta" ? n.zeta : n.eta_star; }
  double other_of(const FitNode& n) const { return name == "zeta" ? n.eta_star : n.zeta; }
};
// Throws std::invalid_argument for a name other than eta_star or zeta.
InvertParam invert_param(const std::string& name);

// eta, L0 and the contact area of a fitted run's scene, for Eq. 18.
void set_eq18_from_run(db::Store& store, std::int64_t run_id, FitNode& n);
// A stored power-law fit of the direction (and study, when given) as a node,
// or nullopt for another kind, direction or study, or a fit that failed.
std::optional<FitNode> fit_node(db::Store& store, const db::ResultRecord& rec,
                                const std::string& direction,
                                const std::optional<std::string>& study);
// The first lever (kFitLevers, other than those in except) in which two fits differ.
std::optional<std::string> differing_lever(const FitNode& a, const FitNode& b,
                                           const std::vector<std::string>& except);
// The latest stored fit per value of the parameter for a direction (of one
// study when given). Throws std::invalid_argument when the fits differ in
// the other parameter too (the surrogate would mix two families).
std::vector<FitNode> surrogate_nodes(db::Store& store, const std::string& direction,
                                     const std::optional<std::string>& study,
                                     const InvertParam& param);
// theta_d (deg) of the surrogate; NaN outside the nodes' range.
double surrogate_theta(const std::vector<FitNode>& nodes, double ca, double x,
                       const std::string& direction);
// The surrogate's inversion over its nodes' range.
calibration::InversionResult invert_surrogate(const std::vector<calibration::LabPoint>& lab,
                                              const std::vector<FitNode>& nodes,
                                              const std::string& direction);
// The misfit of one node's curve (a simulated value) against the lab curve.
double node_misfit(const std::vector<calibration::LabPoint>& lab, const FitNode& node,
                   const std::string& direction);

// Runs the sweep at one value of the parameter and fits it: the node, or nullopt with `error` set.
using SimulateAt = std::function<std::optional<FitNode>(double x, std::string& error)>;

struct RefineOptions {
  int max_simulations = 4;            // the cap: new values simulated at most
  double value_lo = 0, value_hi = 0;  // allowed values (Pa s); outside the nodes' is extrapolation
  std::string label = "eta*";         // the parameter, as messages write it
  // Stop when the surrogate's misfit predicted at the simulated value agrees
  // with the simulation's own misfit to this fraction, or to a chi^2 of 1
  // over the lab points (the surrogate is right where it matters) ...
  double misfit_rel_tol = 0.05;
  // ... or when a simulated value lies within this fraction of the best one
  // (never finer than 1e-4 of the allowed range) ...
  double value_rel_tol = 0.01;
  // ... or within this fraction of the statistical interval's half-width, so
  // that what interpolation may still be wrong by is small beside what the
  // lab data cannot tell apart.
  double interval_fraction = 0.25;
};

struct RefineStep {
  double value = 0;
  std::string reason;           // "between simulated a and b" / "outside the data ..."
  double predicted_misfit = 0;  // the surrogate's, at value, before the simulation
  double simulated_misfit = 0;  // the new node's own (NaN when the simulation failed)
  double best_after = 0, misfit_after = 0;
};

struct RefinedInversion {
  calibration::InversionResult inv;  // over the final nodes
  std::vector<FitNode> nodes;        // sorted by value, the new ones included
  std::vector<RefineStep> steps;
  std::string stop_reason;
  // The simulated node at the best value (within the tolerance) and its
  // misfit: the verification, when refinement ended on one.
  std::optional<FitNode> node_at_best;
  double node_at_best_misfit = 0;
};

// Throws std::invalid_argument for fewer than 2 nodes or bounds that do not
// contain the nodes.
RefinedInversion refine_inversion(const std::vector<calibration::LabPoint>& lab,
                                  std::vector<FitNode> nodes, const std::string& direction,
                                  const SimulateAt& simulate, const RefineOptions& opt);

}  // namespace dca::studies
