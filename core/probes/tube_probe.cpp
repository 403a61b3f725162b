#include "core/probes/tube_probe.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "core/probes/circle_fit.hpp"

namespace dca::core {

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// The circle's angle with the vertical wall x = xw, at the intersection nearest
// y_end (the interface's end there); y_contact gets that intersection's height.
double wall_angle(const Circle& c, double xw, bool left, double y_end, double& y_contact) {
  const double dy = std::sqrt(std::max(0.0, c.R * c.R - (xw - c.xc) * (xw - c.xc)));
  const bool upper = std::abs(c.yc + dy - y_end) <= std::abs(c.yc - dy - y_end);
  const ContactAngle a = contact_angle_vertical(c, xw, left, upper);
  y_contact = a.y_contact;
  return a.theta_deg;
}

// A near-wall circle through pts (ordered from the wall outwards), met with the wall.
double local_angle(const std::vector<Eigen::Vector2d>& pts, double xw, bool left) {
  if (pts.size() < 3) return kNan;
  try {
    double y = 0;
    return wall_angle(fit_circle(pts).circle, xw, left, pts.front()[1], y);
  } catch (const std::invalid_argument&) {
    return kNan;
  }
}

// Least-squares slope of the heights of pts against their distance from the
// wall x = xw.
double near_slope(const std::vector<Eigen::Vector2d>& pts, double xw) {
  if (pts.size() < 2) return kNan;
  double sn = 0, sh = 0, snn = 0, snh = 0;
  for (const auto& q : pts) {
    const double n = std::abs(q[0] - xw);
    sn += n, sh += q[1], snn += n * n, snh += n * q[1];
  }
  const double k = static_cast<double>(pts.size()), det = k * snn - sn * sn;
  return det > 0 ? (k * snh - sn * sh) / det : kNan;
}

}  // namespace

TubeMeasurement measure_tube(const Particles<2>& p, const TubeProbeSpec& spec, double L0,
                             double x_left, double x_right, double reach) {
  TubeMeasurement m;
  m.x_wall_left = x_left;
  m.x_wall_right = x_right;
  // Column k spans [x_left + k L0, x_left + (k + 1) L0).
  const int nb = static_cast<int>(std::floor((x_right - x_left) / L0 + 1e-9));
  const double from = spec.macro_from_over_L0 > 0 ? spec.macro_from_over_L0 * L0 : reach;
  const int k0 = static_cast<int>(std::ceil(from / L0 - 1e-9)), k1 = nb - k0;  // macro: [k0, k1)
  if (k1 - k0 < 3) {
    m.error = "the channel is too narrow for a macroscopic fit beyond the forces' reach";
    return m;
  }
  std::vector<int> top(nb, -1);
  m.y_first_left = m.y_first_right = -kInf;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.phase[i] != Phase::liquid) continue;
    const double x = p.x[i][0], y = p.x[i][1];
    if (x - x_left < 1.5 * L0) m.y_first_left = std::max(m.y_first_left, y);
    if (x_right - x < 1.5 * L0) m.y_first_right = std::max(m.y_first_right, y);
    if (x < x_left || x >= x_left + nb * L0) continue;
    const int b = std::min(nb - 1, static_cast<int>((x - x_left) / L0));
    if (top[b] < 0 || y > p.x[top[b]][1]) top[b] = static_cast<int>(i);
  }
  auto columns = [&](int a, int b) {  // the interface points of columns [a, b)
    std::vector<Eigen::Vector2d> pts;
    for (int k = std::max(a, 0); k < std::min(b, nb); ++k)
      if (top[k] >= 0) pts.push_back(p.x[top[k]]);
    return pts;
  };
  const int e = static_cast<int>(std::lround(spec.exclude_layers));
  const int w = static_cast<int>(std::lround(spec.local_width_over_L0));
  m.local_left = local_angle(columns(e, e + w), x_left, true);
  std::vector<Eigen::Vector2d> rl = columns(nb - e - w, nb - e);
  std::reverse(rl.begin(), rl.end());
  m.local_right = local_angle(rl, x_right, false);
  m.near_slope_left = near_slope(columns(1, 4), x_left);
  m.near_slope_right = near_slope(columns(nb - 4, nb - 1), x_right);

  const std::vector<Eigen::Vector2d> pts = columns(k0, k1);
  m.n = pts.size();
  if (pts.size() < 3) {
    m.error = "fewer than 3 interface points";
    return m;
  }
  try {
    const CircleFit f = fit_circle(pts);
    const Circle& c = f.circle;
    m.theta_left = wall_angle(c, x_left, true, pts.front()[1], m.y_contact_left);
    m.theta_right = wall_angle(c, x_right, false, pts.back()[1], m.y_contact_right);
    m.theta_mean = 0.5 * (m.theta_left + m.theta_right);
    const double xm = 0.5 * (x_left + x_right);
    const double dy = std::sqrt(std::max(0.0, c.R * c.R - (xm - c.xc) * (xm - c.xc)));
    const double mid_end = pts[pts.size() / 2][1];
    m.y_apex =
        std::abs(c.yc + dy - mid_end) <= std::abs(c.yc - dy - mid_end) ? c.yc + dy : c.yc - dy;
    m.radius = m.y_apex < c.yc ? c.R : -c.R;
    m.circle_x = c.xc;
    m.circle_y = c.yc;
    m.rms = f.rms;
    m.ok = true;
  } catch (const std::invalid_argument& e) {
    m.error = e.what();
  }
  return m;
}

}  // namespace dca::core
