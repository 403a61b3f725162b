// libFuzzer target: the lab CSV reader. parse_lab_curve may throw
// LabCurveError only; the points it returns must satisfy what it promises
// (0 < theta_d < 180, ca > 0, sigma 0 or > 0, direction "", advancing or
// receding). Each input is read without and with eta and gamma (a speed
// column needs them).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "calibration/lab_curve.hpp"
#include "tests/fuzz/fuzz_common.hpp"

namespace {

using dca::calibration::LabPoint;

void check_points(const std::vector<LabPoint>& pts) {
  if (pts.empty()) dca::fuzz::finding("parse_lab_curve", "returned no points without throwing");
  for (const auto& p : pts) {
    if (!(p.theta_d > 0 && p.theta_d < 180))
      dca::fuzz::finding("parse_lab_curve", "theta_d " + std::to_string(p.theta_d));
    if (!(p.ca > 0) || std::isnan(p.ca))
      dca::fuzz::finding("parse_lab_curve", "ca " + std::to_string(p.ca));
    if (!(p.sigma == 0 || p.sigma > 0) || !std::isfinite(p.sigma))
      dca::fuzz::finding("parse_lab_curve", "sigma " + std::to_string(p.sigma));
    if (!p.direction.empty() && p.direction != "advancing" && p.direction != "receding")
      dca::fuzz::finding("parse_lab_curve", "direction '" + p.direction + "'");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  dca::fuzz::expect_only_documented("parse_lab_curve", [&] {
    for (const bool given : {false, true}) {
      const std::optional<double> eta = given ? std::optional<double>(1e-3) : std::nullopt;
      const std::optional<double> gamma = given ? std::optional<double>(0.072) : std::nullopt;
      try {
        check_points(dca::calibration::parse_lab_curve(text, "fuzz.csv", eta, gamma));
      } catch (const dca::calibration::LabCurveError&) {
      }
    }
  });
  return 0;
}
