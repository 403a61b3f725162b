// A measured dynamic-angle curve from a lab CSV: a header line, then one row
// per point. Columns (any order): ca, or speed (contact-line speed, m/s, with
// eta and gamma given to form Ca = eta speed / gamma); theta_d (degrees);
// optional direction (advancing | receding) and sigma (the angle's standard
// error, degrees). Lines starting with '#' and blank lines are skipped.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace dca::calibration {

class LabCurveError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct LabPoint {
  double ca = 0, theta_d = 0, sigma = 0;  // sigma 0: not given
  std::string direction;                  // "" when the file has no direction column
};

// Throws LabCurveError naming the file, the line and the column.
std::vector<LabPoint> read_lab_curve(const std::string& path, std::optional<double> eta = {},
                                     std::optional<double> gamma = {});
std::vector<LabPoint> parse_lab_curve(const std::string& text, const std::string& name,
                                      std::optional<double> eta = {},
                                      std::optional<double> gamma = {});

}  // namespace dca::calibration
