#include "core/probes/circle_fit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

namespace dca::core {

namespace {

// Both fits run on points centred on their centroid and divided by their spread
// (RMS distance from the centroid): SPH coordinates are ~1e-3 m, and squaring them
// in the Kasa system would otherwise cost conditioning for nothing.
struct Normalised {
  Eigen::Vector2d centroid;
  double spread;
  Eigen::MatrixX2d u;  // (p - centroid) / spread, one row per point
};

// Collinearity criterion, in units of the spread: past R = 1e6 x spread the
// points' sagitta (~spread^2 / R) is ~1e-6 of their spread, below any physical
// noise, so the arc cannot be told from a line and its angle with a wall would be
// noise; it is refused rather than returned.
constexpr double kMaxRadiusOverSpread = 1e6;
// Exactly collinear (or coincident) points make the Kasa design matrix [u v 1]
// rank-deficient: its smallest singular value drops to round-off. 1e-10 of the
// largest sits well above round-off (~1e-16) and well below that of any arc the
// radius criterion accepts (about 0.45 spread / R for evenly spaced points, so
// >= 4e-7).
constexpr double kMinSingularRatio = 1e-10;

Normalised normalise(const std::vector<Eigen::Vector2d>& pts) {
  if (pts.size() < 3)
    throw std::invalid_argument("fit_circle: need at least 3 points, got " +
                                std::to_string(pts.size()));
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (!pts[i].allFinite())
      throw std::invalid_argument("fit_circle: point " + std::to_string(i) +
                                  " has a non-finite coordinate");
  Normalised q;
  const auto n = static_cast<Eigen::Index>(pts.size());
  q.centroid.setZero();
  for (const auto& p : pts) q.centroid += p;
  q.centroid /= static_cast<double>(n);
  q.u.resize(n, 2);
  for (Eigen::Index i = 0; i < n; ++i) q.u.row(i) = (pts[i] - q.centroid).transpose();
  q.spread = std::sqrt(q.u.squaredNorm() / static_cast<double>(n));
  if (!(q.spread > 0) || !std::isfinite(q.spread))
    throw std::invalid_argument("fit_circle: points coincide (zero spread)");
  q.u /= q.spread;
  return q;
}

// Kasa in normalised coordinates: returns (a, b, r), centre (a, b), radius r.
Eigen::Vector3d kasa_normalised(const Normalised& q) {
  const Eigen::Index n = q.u.rows();
  Eigen::MatrixXd A(n, 3);
  Eigen::VectorXd rhs(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    A(i, 0) = q.u(i, 0);
    A(i, 1) = q.u(i, 1);
    A(i, 2) = 1.0;
    rhs(i) = -q.u.row(i).squaredNorm();
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const auto& sv = svd.singularValues();
  if (!(sv(2) > kMinSingularRatio * sv(0)))
    throw std::invalid_argument(
        "fit_circle: points are collinear (algebraic circle system is singular)");
  const Eigen::Vector3d def = svd.solve(rhs);  // x^2 + y^2 + D x + E y + F = 0
  const double a = -0.5 * def(0), b = -0.5 * def(1);
  // Centred data make F = -mean(|u|^2) = -1, so r^2 = a^2 + b^2 + 1 > 0.
  const double r = std::sqrt(a * a + b * b - def(2));
  if (!std::isfinite(r) || r > kMaxRadiusOverSpread) {
    std::ostringstream m;
    m << "fit_circle: points are nearly collinear (algebraic radius " << r << " x spread exceeds "
      << kMaxRadiusOverSpread << ")";
    throw std::invalid_argument(m.str());
  }
  return {a, b, r};
}

double half_cost(const Normalised& q, const Eigen::Vector3d& x) {
  double s = 0;
  for (Eigen::Index i = 0; i < q.u.rows(); ++i) {
    const double f = std::hypot(q.u(i, 0) - x(0), q.u(i, 1) - x(1)) - x(2);
    s += f * f;
  }
  return 0.5 * s;
}

Circle to_physical(const Normalised& q, const Eigen::Vector3d& x) {
  return {q.centroid.x() + q.spread * x(0), q.centroid.y() + q.spread * x(1), q.spread * x(2)};
}

void check_finite(const char* who, std::initializer_list<double> v) {
  for (double d : v)
    if (!std::isfinite(d)) throw std::invalid_argument(std::string(who) + ": non-finite input");
}

constexpr double kDeg = 180.0 / std::numbers::pi;

}  // namespace

Circle fit_circle_kasa(const std::vector<Eigen::Vector2d>& pts) {
  const Normalised q = normalise(pts);
  return to_physical(q, kasa_normalised(q));
}

CircleFit fit_circle(const std::vector<Eigen::Vector2d>& pts) {
  const Normalised q = normalise(pts);
  const Eigen::Index n = q.u.rows();
  Eigen::Vector3d x = kasa_normalised(q);
  double cost = half_cost(q, x);

  // Levenberg-Marquardt with Marquardt's diagonal scaling: (J^T J + lambda diag(J^T J))
  // delta = -J^T f, residual f_i = |u_i - c| - r, so df/dc = -(u_i - c)/|u_i - c|,
  // df/dr = -1. A step that does not lower the cost is refused and lambda raised;
  // either way a step below 1e-12 of |x| means no further progress is possible.
  constexpr int kMaxIterations = 100;
  constexpr double kRelStep = 1e-12;
  double lambda = 1e-3;
  int it = 0;
  Eigen::Matrix3d H;
  Eigen::Vector3d g;
  bool fresh = false;  // H, g belong to the current x
  while (it < kMaxIterations) {
    if (!fresh) {
      H.setZero();
      g.setZero();
      for (Eigen::Index i = 0; i < n; ++i) {
        const double dx = q.u(i, 0) - x(0), dy = q.u(i, 1) - x(1);
        const double d = std::hypot(dx, dy);
        // A point on the centre has no defined direction; it pulls only on r.
        const Eigen::Vector3d Ji =
            d > 0 ? Eigen::Vector3d(-dx / d, -dy / d, -1.0) : Eigen::Vector3d(0, 0, -1.0);
        H.noalias() += Ji * Ji.transpose();
        g += Ji * (d - x(2));
      }
      fresh = true;
    }
    Eigen::Matrix3d Hd = H;
    for (int k = 0; k < 3; ++k) Hd(k, k) += lambda * std::max(H(k, k), 1e-12 * H.trace());
    const Eigen::Vector3d delta = Hd.ldlt().solve(-g);
    ++it;
    const Eigen::Vector3d xt = x + delta;
    const double ct =
        xt(2) > 0 && xt.allFinite() ? half_cost(q, xt) : std::numeric_limits<double>::infinity();
    const bool tiny = delta.norm() <= kRelStep * x.norm();
    if (ct < cost) {
      x = xt;
      cost = ct;
      lambda = std::max(lambda * 0.1, 1e-12);
      fresh = false;
    } else {
      lambda *= 10.0;
    }
    if (tiny || !delta.allFinite()) break;
  }

  if (!std::isfinite(x(2)) || x(2) > kMaxRadiusOverSpread) {
    std::ostringstream m;
    m << "fit_circle: points are nearly collinear (geometric radius " << x(2)
      << " x spread exceeds " << kMaxRadiusOverSpread << ")";
    throw std::invalid_argument(m.str());
  }
  return {to_physical(q, x), q.spread * std::sqrt(2.0 * cost / static_cast<double>(n)),
          static_cast<std::size_t>(n), it};
}

ContactAngle contact_angle(const Circle& c, double y_wall, bool right_side,
                           double y_liquid_side_sign) {
  check_finite("contact_angle", {c.xc, c.yc, c.R, y_wall, y_liquid_side_sign});
  if (!(c.R > 0)) throw std::invalid_argument("contact_angle: circle radius must be > 0");
  if (y_liquid_side_sign == 0)
    throw std::invalid_argument("contact_angle: y_liquid_side_sign must be nonzero");
  const double d = y_wall - c.yc;
  if (std::abs(d) > c.R) {
    std::ostringstream m;
    m << "contact_angle: circle (yc = " << c.yc << ", R = " << c.R
      << ") does not meet the wall y = " << y_wall;
    throw std::invalid_argument(m.str());
  }
  // At the right intersection P - C = (h, d); the tangent pointing into y > y_wall
  // is (-d, h) / R and the wall ray into the liquid (inside the circle) is (-1, 0):
  // cos(theta) = d / R. The left intersection mirrors it; a liquid below the wall
  // reflects y, flipping the sign of d.
  const double s = y_liquid_side_sign > 0 ? 1.0 : -1.0;
  const double h = std::sqrt(std::max(c.R * c.R - d * d, 0.0));
  const double cos_t = std::clamp(s * d / c.R, -1.0, 1.0);
  return {std::acos(cos_t) * kDeg, right_side ? c.xc + h : c.xc - h, right_side, y_wall};
}

ContactAngle contact_angle_vertical(const Circle& c, double x_wall, bool liquid_on_positive_x_side,
                                    bool upper_intersection) {
  check_finite("contact_angle_vertical", {c.xc, c.yc, c.R, x_wall});
  if (!(c.R > 0)) throw std::invalid_argument("contact_angle_vertical: circle radius must be > 0");
  const double a = x_wall - c.xc;
  if (std::abs(a) > c.R) {
    std::ostringstream m;
    m << "contact_angle_vertical: circle (xc = " << c.xc << ", R = " << c.R
      << ") does not meet the wall x = " << x_wall;
    throw std::invalid_argument(m.str());
  }
  // P - C = (a, s_y k), k = sqrt(R^2 - a^2). The tangent (perpendicular to P - C)
  // that points to the liquid's side (s_x t_x >= 0) is t = (s_x k, -s_x s_y a) / R;
  // the wall ray into the liquid is (0, -1); cos(theta) = t . (0, -1).
  const double sx = liquid_on_positive_x_side ? 1.0 : -1.0;
  const double sy = upper_intersection ? 1.0 : -1.0;
  const double k = std::sqrt(std::max(c.R * c.R - a * a, 0.0));
  const double cos_t = std::clamp(sx * sy * a / c.R, -1.0, 1.0);
  return {std::acos(cos_t) * kDeg, x_wall, !liquid_on_positive_x_side, c.yc + sy * k};
}

}  // namespace dca::core
