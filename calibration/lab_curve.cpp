#include "calibration/lab_curve.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace dca::calibration {
namespace {

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

}  // namespace

std::vector<LabPoint> parse_lab_curve(const std::string& text, const std::string& name,
                                      std::optional<double> eta, std::optional<double> gamma) {
  auto fail = [&](int line, const std::string& what) -> LabCurveError {
    std::string where = name;
    if (line > 0) where += ':' + std::to_string(line);
    return LabCurveError(where + ": " + what);
  };
  std::stringstream ss(text);
  std::string line;
  int ln = 0;
  std::vector<std::string> header;
  int c_ca = -1, c_speed = -1, c_theta = -1, c_dir = -1, c_sigma = -1;
  std::vector<LabPoint> pts;
  while (std::getline(ss, line)) {
    ++ln;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const auto cells = split(t);
    if (header.empty()) {
      header = cells;
      for (int k = 0; k < static_cast<int>(cells.size()); ++k) {
        const std::string& h = cells[k];
        int* slot = h == "ca"          ? &c_ca
                    : h == "speed"     ? &c_speed
                    : h == "theta_d"   ? &c_theta
                    : h == "direction" ? &c_dir
                    : h == "sigma"     ? &c_sigma
                                       : nullptr;
        if (!slot)
          throw fail(
              ln, "unknown column '" + h + "'; allowed ca (or speed), theta_d, direction, sigma");
        if (*slot >= 0) throw fail(ln, "column '" + h + "' appears twice");
        *slot = k;
      }
      if (c_theta < 0) throw fail(ln, "missing column theta_d (degrees)");
      if ((c_ca < 0) == (c_speed < 0))
        throw fail(ln, "give exactly one of the columns ca and speed");
      if (c_speed >= 0 && !(eta && gamma && *eta > 0 && *gamma > 0))
        throw fail(ln, "a speed column needs eta (Pa s) and gamma (N/m) > 0 to form Ca");
      continue;
    }
    if (cells.size() != header.size())
      throw fail(ln, std::to_string(cells.size()) + " cells, the header has " +
                         std::to_string(header.size()));
    auto number = [&](int col) {
      const std::string& s = cells[col];
      char* end = nullptr;
      const double v = std::strtod(s.c_str(), &end);
      if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v))
        throw fail(ln, "column " + header[col] + ": '" + s + "' is not a finite number");
      return v;
    };
    LabPoint p;
    p.theta_d = number(c_theta);
    if (!(p.theta_d > 0 && p.theta_d < 180))
      throw fail(ln, "theta_d = " + cells[c_theta] + " is outside (0, 180) degrees");
    if (c_ca >= 0) {
      p.ca = number(c_ca);
      if (!(p.ca > 0)) throw fail(ln, "ca = " + cells[c_ca] + " must be > 0");
    } else {
      const double v = number(c_speed);
      if (!(v > 0)) throw fail(ln, "speed = " + cells[c_speed] + " must be > 0 m/s");
      p.ca = *eta * v / *gamma;
      // A denormal speed underflows to Ca = 0, a huge one overflows (fuzz_lab_csv
      // found "34e-324" passing as a positive speed with Ca = 0).
      if (!(p.ca > 0) || !std::isfinite(p.ca)) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.3g", p.ca);
        throw fail(ln, "speed = " + cells[c_speed] + " m/s gives Ca = eta speed / gamma = " + buf +
                           "; allowed a finite Ca > 0");
      }
    }
    if (c_sigma >= 0) {
      p.sigma = number(c_sigma);
      if (!(p.sigma > 0)) throw fail(ln, "sigma = " + cells[c_sigma] + " must be > 0 degrees");
    }
    if (c_dir >= 0) {
      p.direction = cells[c_dir];
      if (p.direction != "advancing" && p.direction != "receding")
        throw fail(ln, "direction '" + p.direction + "'; allowed advancing, receding");
    }
    pts.push_back(p);
  }
  if (header.empty()) throw fail(0, "empty file (no header line)");
  if (pts.empty()) throw fail(0, "no data rows after the header");
  return pts;
}

std::vector<LabPoint> read_lab_curve(const std::string& path, std::optional<double> eta,
                                     std::optional<double> gamma) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw LabCurveError("cannot open '" + path + "'");
  std::stringstream ss;
  ss << f.rdbuf();
  return parse_lab_curve(ss.str(), path, eta, gamma);
}

}  // namespace dca::calibration
