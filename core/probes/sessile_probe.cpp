#include "core/probes/sessile_probe.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "core/probes/circle_fit.hpp"

namespace dca::core {
namespace {

// The fitted circle and its residual, for figures and diagnostics.
void keep_circle(SessileSide& s, const CircleFit& f) {
  s.rms = f.rms;
  s.circle_x = f.circle.xc;
  s.circle_y = f.circle.yc;
  s.circle_r = f.circle.R;
  s.ok = true;
}

// The angle is taken from the fitted points' side of the circle, not from which
// side of the circle the liquid is: a short local arc can bend either way, so
// the contact point is the wall intersection nearest the lowest fitted point,
// and the tangent there is oriented up along the interface. theta is measured
// from the wall direction under the liquid (+x on the left, -x on the right).
SessileSide fit_side(const std::vector<Eigen::Vector2d>& pts, double y_wall, bool right) {
  SessileSide s;
  s.n = pts.size();
  try {
    const CircleFit f = fit_circle(pts);
    const Circle& c = f.circle;
    const double dy = y_wall - c.yc;
    if (std::abs(dy) > c.R) throw std::invalid_argument("the fitted circle does not meet the wall");
    const double dx = std::sqrt(c.R * c.R - dy * dy);
    const auto lowest = *std::min_element(pts.begin(), pts.end(),
                                          [](const auto& a, const auto& b) { return a[1] < b[1]; });
    const double xa = c.xc - dx, xb = c.xc + dx;
    const double xp = std::abs(xa - lowest[0]) <= std::abs(xb - lowest[0]) ? xa : xb;
    Eigen::Vector2d t(-(y_wall - c.yc), xp - c.xc);  // perpendicular to the radius
    if (t[1] < 0) t = -t;
    s.theta_deg = std::atan2(t[1], right ? -t[0] : t[0]) * 180.0 / std::numbers::pi;
    s.x_contact = xp;
    keep_circle(s, f);
  } catch (const std::invalid_argument& e) {
    s.error = e.what();
  }
  return s;
}

// One circle through the whole cap's interface, met with the wall line y_wall
// under the liquid (contact_angle: cos(theta) = (y_wall - yc) / R).
SessileSide fit_macro(const std::vector<Eigen::Vector2d>& pts, double y_wall) {
  SessileSide s;
  s.n = pts.size();
  try {
    const CircleFit f = fit_circle(pts);
    const ContactAngle a = contact_angle(f.circle, y_wall, true);
    s.theta_deg = a.theta_deg;
    s.x_contact = a.x_contact;
    keep_circle(s, f);
  } catch (const std::invalid_argument& e) {
    s.error = e.what();
  }
  return s;
}

}  // namespace

double cap_angle_deg(double area, double height) {
  if (!(area > 0) || !(height > 0)) return std::numeric_limits<double>::quiet_NaN();
  // (1 - cos t)^2 / (t - sin t cos t) rises from 0 (t -> 0) to 4/pi (t = pi).
  const double r = height * height / area;
  auto f = [](double t) {
    return (1 - std::cos(t)) * (1 - std::cos(t)) / (t - std::sin(t) * std::cos(t));
  };
  if (r >= f(std::numbers::pi)) return 180.0;
  double lo = 1e-9, hi = std::numbers::pi;
  for (int k = 0; k < 200 && hi - lo > 1e-14; ++k) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) < r ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi) * 180.0 / std::numbers::pi;
}

SessileMeasurement measure_sessile(const Particles<2>& p, const SessileProbeSpec& spec, double L0,
                                   double y_wall, double reach) {
  SessileMeasurement m;
  m.y_wall = y_wall;
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  double mass = 0;
  double y_max = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.phase[i] != Phase::liquid) continue;
    c += p.m[i] * p.x[i];
    mass += p.m[i];
    m.kinetic_energy += 0.5 * p.m[i] * p.v[i].squaredNorm();
    m.area += p.m[i] / p.rho[i];
    y_max = std::max(y_max, p.x[i][1]);
  }
  if (mass <= 0) return m;
  c /= mass;
  m.v_rms = std::sqrt(2 * m.kinetic_energy / mass);

  // Outermost interface particle per angular bin about the centroid.
  const double y_cut = y_wall + spec.exclude_layers * L0;
  constexpr int nbins = 256;
  std::vector<int> best(nbins, -1);
  std::vector<double> best_r(nbins, -1);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.phase[i] != Phase::liquid || p.ksum[i] >= spec.surface_threshold || p.x[i][1] < y_cut)
      continue;
    const Eigen::Vector2d d = p.x[i] - c;
    const double phi = std::atan2(d[1], d[0]) + std::numbers::pi;
    const int b = std::min(nbins - 1, static_cast<int>(phi / (2 * std::numbers::pi) * nbins));
    if (d.norm() > best_r[b]) best_r[b] = d.norm(), best[b] = static_cast<int>(i);
  }
  std::vector<Eigen::Vector2d> left, right, cap;
  const double y_top = y_cut + spec.fit_height_over_L0 * L0;
  const double y_macro =
      y_wall + (spec.macro_from_over_L0 > 0 ? spec.macro_from_over_L0 * L0 : reach);
  for (int b = 0; b < nbins; ++b) {
    if (best[b] < 0) continue;
    ++m.interface_points;
    const Eigen::Vector2d& x = p.x[best[b]];
    if (x[1] >= y_macro) cap.push_back(x);
    if (x[1] > y_top) continue;
    (x[0] < c[0] ? left : right).push_back(x);
  }
  m.left = fit_side(left, y_wall, false);
  m.right = fit_side(right, y_wall, true);
  m.macro = fit_macro(cap, y_wall);

  m.height = y_max + 0.5 * L0 - y_wall;
  m.theta_cap = cap_angle_deg(m.area, m.height);

  // Foot: liquid in the excluded band beyond a contact point.
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.phase[i] != Phase::liquid || p.x[i][1] >= y_cut) continue;
    if (m.left.ok) m.left.foot = std::max(m.left.foot, m.left.x_contact - p.x[i][0]);
    if (m.right.ok) m.right.foot = std::max(m.right.foot, p.x[i][0] - m.right.x_contact);
  }
  for (SessileSide* s : {&m.left, &m.right})
    if (s->foot < 2 * L0) s->foot = 0;

  int n = 0;
  for (const SessileSide* s : {&m.left, &m.right})
    if (s->ok) m.theta_mean += s->theta_deg, ++n;
  m.theta_mean = n ? m.theta_mean / n : std::numeric_limits<double>::quiet_NaN();
  return m;
}

}  // namespace dca::core
