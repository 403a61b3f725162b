#include "core/probes/slip_probe.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace dca::core {

namespace {

// Where the fit looks: the central window_fraction of the liquid's length
// (xc +- half) and liquid at least exclude_layers L0 from either wall (y0..y1).
struct FitWindow {
  bool ok = false;  // there is liquid
  double xc = 0, half = 0, y0 = 0, y1 = 0;
  bool in_x(const Particles<2>& p, std::size_t i) const {
    return p.phase[i] == Phase::liquid && std::abs(p.x[i][0] - xc) <= half;
  }
};

FitWindow fit_window(const Particles<2>& p, const SlipProbeSpec& spec, double L0,
                     const SlipWalls& w) {
  FitWindow f;
  double x_lo = kInf, x_hi = -kInf;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.phase[i] == Phase::liquid)
      x_lo = std::min(x_lo, p.x[i][0]), x_hi = std::max(x_hi, p.x[i][0]);
  if (!(x_hi > x_lo)) return f;
  f.ok = true;
  f.xc = 0.5 * (x_lo + x_hi), f.half = 0.5 * spec.window_fraction * (x_hi - x_lo);
  f.y0 = w.y_bottom + spec.exclude_layers * L0, f.y1 = w.y_top - spec.exclude_layers * L0;
  return f;
}

// The mean u of the window's liquid within L0 of each wall.
void first_layer_means(const Particles<2>& p, const FitWindow& f, double L0, const SlipWalls& w,
                       SlipMeasurement& m) {
  double fb = 0, nb = 0, ft = 0, nt = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!f.in_x(p, i)) continue;
    const double y = p.x[i][1], u = p.v[i][0];
    if (y - w.y_bottom < L0) fb += u, ++nb;
    if (w.y_top - y < L0) ft += u, ++nt;
  }
  m.u_first_bottom = nb ? fb / nb : 0;
  m.u_first_top = nt ? ft / nt : 0;
}

SlipSums window_sums(const Particles<2>& p, const FitWindow& f, const SlipWalls& w) {
  SlipSums out;
  const double ym = 0.5 * (w.y_bottom + w.y_top), hh = 0.5 * (w.y_top - w.y_bottom);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!f.in_x(p, i)) continue;
    const double y = p.x[i][1], u = p.v[i][0];
    if (y < f.y0 || y > f.y1) continue;
    const double d = (y - ym) / hh;  // in half-heights: the normal equations stay well scaled
    out.n += 1, out.s1 += d, out.s2 += d * d, out.s3 += d * d * d, out.s4 += d * d * d * d;
    out.u += u, out.s1u += d * u, out.s2u += d * d * u;
  }
  return out;
}

}  // namespace

SlipMeasurement measure_slip(const Particles<2>& p, const SlipProbeSpec& spec, double L0,
                             const SlipWalls& w) {
  const FitWindow win = fit_window(p, spec, L0, w);
  if (!win.ok) {
    SlipMeasurement m;
    m.error = "no liquid";
    return m;
  }
  // Poiseuille: the parabola of the window's sums.
  if (spec.fit_order >= 2) {
    SlipMeasurement m = fit_slip_sums(window_sums(p, win, w), spec, w);
    first_layer_means(p, win, L0, w, m);
    return m;
  }
  SlipMeasurement m;
  first_layer_means(p, win, L0, w, m);
  // Least squares u = a + b (y - ym) on the window's particles.
  double sy = 0, su = 0, syy = 0, syu = 0, n = 0;
  const double ym = 0.5 * (w.y_bottom + w.y_top);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!win.in_x(p, i)) continue;
    const double y = p.x[i][1], u = p.v[i][0];
    if (y < win.y0 || y > win.y1) continue;
    const double d = y - ym;
    sy += d, su += u, syy += d * d, syu += d * u, ++n;
  }
  m.n = static_cast<std::size_t>(n);
  const double det = n * syy - sy * sy;
  if (n < 3 || !(det > 0)) {
    m.error = "too few liquid particles in the fit window";
    return m;
  }
  const double b = (n * syu - sy * su) / det, a = (su - b * sy) / n;
  m.shear_rate = b;
  m.u_mid = a;
  // Walls that do not couple (free slip, eta* = 0) leave no shear to measure.
  const double b_ref = std::abs(w.u_top - w.u_bottom) / (w.y_top - w.y_bottom);
  if (!(std::abs(b) > 1e-3 * b_ref)) {
    m.error = "no shear across the layer (free slip: the slip length is unbounded)";
    return m;
  }
  m.slip_bottom = (a + b * (w.y_bottom - ym) - w.u_bottom) / b;
  m.slip_top = (w.u_top - (a + b * (w.y_top - ym))) / b;
  m.slip_mean = 0.5 * (m.slip_bottom + m.slip_top);
  m.ok = true;
  return m;
}

SlipSums& SlipSums::operator+=(const SlipSums& o) {
  n += o.n, s1 += o.s1, s2 += o.s2, s3 += o.s3, s4 += o.s4;
  u += o.u, s1u += o.s1u, s2u += o.s2u;
  return *this;
}

SlipSums slip_sums(const Particles<2>& p, const SlipProbeSpec& spec, double L0,
                   const SlipWalls& w) {
  const FitWindow win = fit_window(p, spec, L0, w);
  return win.ok ? window_sums(p, win, w) : SlipSums{};
}

SlipMeasurement fit_slip_sums(const SlipSums& t, const SlipProbeSpec& spec, const SlipWalls& w) {
  SlipMeasurement m;
  m.n = static_cast<std::size_t>(t.n);
  const bool parabola = spec.fit_order >= 2;
  const double ym = 0.5 * (w.y_bottom + w.y_top), hh = 0.5 * (w.y_top - w.y_bottom);
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  if (parabola) {
    Eigen::Matrix3d a;
    a << t.n, t.s1, t.s2, t.s1, t.s2, t.s3, t.s2, t.s3, t.s4;
    if (t.n < 4 || !(std::abs(a.determinant()) > 0)) {
      m.error = "too few liquid particles in the fit window";
      return m;
    }
    b = a.ldlt().solve(Eigen::Vector3d(t.u, t.s1u, t.s2u));
  } else {
    const double det = t.n * t.s2 - t.s1 * t.s1;
    if (t.n < 3 || !(det > 0)) {
      m.error = "too few liquid particles in the fit window";
      return m;
    }
    b(1) = (t.n * t.s1u - t.s1 * t.u) / det, b(0) = (t.u - b(1) * t.s1) / t.n;
  }
  const double c0 = b(0), c1 = b(1) / hh, c2 = b(2) / (hh * hh);
  const auto u_at = [&](double y) { return c0 + c1 * (y - ym) + c2 * (y - ym) * (y - ym); };
  const auto du_at = [&](double y) { return c1 + 2.0 * c2 * (y - ym); };
  const double gb = du_at(w.y_bottom), gt = du_at(w.y_top);
  const double g_ref = std::max(std::abs(w.u_top - w.u_bottom), std::abs(c0)) / (2.0 * hh);
  m.shear_rate = c1;
  m.u_mid = c0;
  if (!(std::abs(gb) > 1e-3 * g_ref) || !(std::abs(gt) > 1e-3 * g_ref)) {
    m.error = "no shear at a wall (free slip: the slip length is unbounded)";
    return m;
  }
  m.slip_bottom = (u_at(w.y_bottom) - w.u_bottom) / gb;
  m.slip_top = (w.u_top - u_at(w.y_top)) / gt;
  m.slip_mean = 0.5 * (m.slip_bottom + m.slip_top);
  m.ok = true;
  return m;
}

}  // namespace dca::core
