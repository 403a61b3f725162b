// Inversion for several fit levers at once (contact-line friction zeta, a
// Navier wall's slip length, the pinning window theta_r / theta_a, the paper's
// eta*), and for advancing and receding lab curves together. The surrogate is
// the store's power-law fits on a tensor grid over the inverted levers (every
// combination fitted, the other levers shared), per direction: ln A, B,
// theta_s and the Ca threshold interpolated along each lever in turn by the
// monotone cubic of the one-lever surrogate (calibration/pchip.hpp), so that
// a grid of one lever is that surrogate. calibration::invert_parameters does
// the optimisation in the grid's box. No refinement: a --verify sweep at the
// best point, each direction, checks it.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "calibration/inversion.hpp"
#include "db/store.hpp"
#include "studies/eta_star_inversion.hpp"

namespace dca::studies {

// A lever an inversion can search: its name in fits, its scene path, its unit.
struct Lever {
  std::string name, path, label, unit;
};
// eta_star, zeta, slip_length (a Navier wall's), theta_r, theta_a; throws
// std::invalid_argument naming the allowed ones.
Lever lever(const std::string& name);

struct GridSurrogate {
  std::vector<Lever> params;
  std::vector<std::vector<double>> axes;  // each lever's fitted values, ascending
  // Per direction: the fits in row-major order over the axes (the last fastest).
  std::map<std::string, std::vector<FitNode>> nodes;
  std::map<std::string, double> held;  // the other levers, as every fit has them
  // theta_d (deg) at (Ca, x) in a direction; NaN outside the grid's box, for a
  // direction it has no fits of, or where the power law leaves [0, 180].
  double theta(const std::string& direction, double ca, const std::vector<double>& x) const;
  // The fits' common Ca range in a direction (0, 0 when not recorded).
  std::pair<double, double> ca_range(const std::string& direction) const;
};

// The latest fit per grid point of the levers in each direction (of the
// studies named, comma-separated, when given). Throws std::invalid_argument when a grid point has
// no fit (it names it), a lever has fewer than 2 values, or the fits differ in a lever that is not
// inverted.
GridSurrogate grid_surrogate(db::Store& store, const std::vector<std::string>& params,
                             const std::vector<std::string>& directions,
                             const std::optional<std::string>& study);

// Whether any stored power-law fit (of the study, when given) records the lever.
bool fits_record_lever(db::Store& store, const std::string& lever,
                       const std::optional<std::string>& study);

// The inversion of lab points (each with its direction) over the grid's box.
calibration::MultiInversionResult invert_grid(const std::vector<calibration::LabPoint>& lab,
                                              const GridSurrogate& g);

}  // namespace dca::studies
