#include "core/probes/tube_probe.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "core/probes/circle_fit.hpp"

namespace dca::core {

TubeMeasurement measure_tube(const Particles<2>& p, const TubeProbeSpec& spec, double L0,
                             double x_left, double x_right) {
  TubeMeasurement m;
  m.x_wall_left = x_left;
  m.x_wall_right = x_right;
  const double x0 = x_left + spec.exclude_layers * L0, x1 = x_right - spec.exclude_layers * L0;
  const int nb = static_cast<int>(std::floor((x1 - x0) / L0));
  if (nb < 3) {
    m.error = "the channel is too narrow for the excluded layers";
    return m;
  }
  std::vector<int> top(nb, -1);
  m.y_first_left = m.y_first_right = -kInf;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.phase[i] != Phase::liquid) continue;
    const double x = p.x[i][0], y = p.x[i][1];
    if (x - x_left < 1.5 * L0) m.y_first_left = std::max(m.y_first_left, y);
    if (x_right - x < 1.5 * L0) m.y_first_right = std::max(m.y_first_right, y);
    if (x < x0 || x >= x0 + nb * L0) continue;
    const int b = std::min(nb - 1, static_cast<int>((x - x0) / L0));
    if (top[b] < 0 || y > p.x[top[b]][1]) top[b] = static_cast<int>(i);
  }
  std::vector<Eigen::Vector2d> pts;
  for (int b = 0; b < nb; ++b)
    if (top[b] >= 0) pts.push_back(p.x[top[b]]);
  m.n = pts.size();
  if (pts.size() < 3) {
    m.error = "fewer than 3 interface points";
    return m;
  }
  try {
    const CircleFit f = fit_circle(pts);
    const Circle& c = f.circle;
    // The contact line on each wall: the intersection nearest the interface's end.
    auto wall_angle = [&](double xw, bool left, double y_end, double& y_contact) {
      const double dy = std::sqrt(std::max(0.0, c.R * c.R - (xw - c.xc) * (xw - c.xc)));
      const bool upper = std::abs(c.yc + dy - y_end) <= std::abs(c.yc - dy - y_end);
      const ContactAngle a = contact_angle_vertical(c, xw, left, upper);
      y_contact = a.y_contact;
      return a.theta_deg;
    };
    m.theta_left = wall_angle(x_left, true, pts.front()[1], m.y_contact_left);
    m.theta_right = wall_angle(x_right, false, pts.back()[1], m.y_contact_right);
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
