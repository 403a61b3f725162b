// Contact-angle geometry (docs/model.md "Measuring the meniscus", "Analytic checks"):
// a circle fitted to interface points, and the angle, measured through the liquid,
// between a straight wall and the circle's tangent where the two meet. Pure
// functions on 2D points; no engine types, so the engine's probes and the tests
// share one definition of the angle.
//
// The fit is geometric (orthogonal distances), not algebraic: the algebraic
// (Kasa) fit minimises (|p - c|^2 - R^2)^2, which weights points by ~R and
// shrinks the radius on short noisy arcs; docs/model.md measured a 15-20 degree bias
// on the short zig-zag menisci of SPH. Kasa is kept only as the starting point.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace dca::core {

struct Circle {
  double xc, yc, R;
};

struct CircleFit {
  Circle circle;
  double rms;      // RMS orthogonal residual |p - c| - R of the final circle
  std::size_t n;   // points fitted
  int iterations;  // Levenberg-Marquardt steps tried (accepted or not)
};

// Algebraic (Kasa) fit: linear least squares on x^2 + y^2 + D x + E y + F = 0.
// Exact for points on a circle; biased (radius too small) on short noisy arcs.
// Throws std::invalid_argument for < 3 points, non-finite coordinates, coincident
// or (nearly) collinear points.
Circle fit_circle_kasa(const std::vector<Eigen::Vector2d>& pts);

// Geometric least-squares circle: minimises sum (|p_i - c| - R)^2 by
// Levenberg-Marquardt from the Kasa circle; stops when the relative step falls
// below 1e-12 or after 100 steps. Same throws as fit_circle_kasa, and also when
// the geometric fit runs off to a radius above 1e6 x the point spread.
CircleFit fit_circle(const std::vector<Eigen::Vector2d>& pts);

struct ContactAngle {
  double theta_deg;      // through the liquid, in [0, 180]
  double x_contact;      // contact point; for contact_angle_vertical this is x_wall
  bool right_side;       // the intersection (horizontal wall) or the wall (vertical) on the right
  double y_contact = 0;  // contact point; for contact_angle this is y_wall
};

// Horizontal wall y = y_wall with the liquid on its +y side (y_liquid_side_sign > 0,
// a sessile drop) or its -y side (< 0, a pendant drop under a ceiling), and the
// liquid inside the circle near the contact line (a convex cap):
//   cos(theta) = s (y_wall - yc) / R,  s = sign(y_liquid_side_sign),
// the same at both intersections, x_contact = xc +- sqrt(R^2 - (y_wall - yc)^2)
// (+ for right_side). A sessile cap with its centre below the wall is hydrophilic
// (theta < 90). Left and right angles differ only when separate circles are
// fitted near each contact line; right_side picks the intersection that is the
// contact line of that circle. A locally concave interface (centre of curvature
// outside the liquid) is not this case: its angle is 180 - theta at the other
// intersection. Throws std::invalid_argument if the circle misses the wall
// (|y_wall - yc| > R), or for a non-finite input, R <= 0, or a zero side sign.
ContactAngle contact_angle(const Circle& c, double y_wall, bool right_side,
                           double y_liquid_side_sign = +1);

// Vertical wall x = x_wall (the capillary tube's side walls, docs/model.md scene 3),
// the liquid on its +x side (liquid_on_positive_x_side: the left wall) or -x side
// (the right wall), and the liquid *below* the meniscus, as in the tube where it
// stands on the bottom substrate. The contact point is the upper or lower
// intersection y = yc +- sqrt(R^2 - (x_wall - xc)^2). theta is the angle between
// the wall ray pointing down from the contact point and the tangent pointing into
// the liquid's side of the wall:
//   cos(theta) = s_x s_y (x_wall - xc) / R,
// s_x = +1 for liquid on the +x side, s_y = +1 for the upper intersection.
// The upper intersection is the contact line of a convex meniscus (centre below,
// theta > 90), the lower one that of a concave meniscus (centre above, theta < 90):
// pass the intersection nearest the interface points. Check: a slit of width w has
// a circular meniscus centred on its midline with R = w / (2 |cos(theta)|), which
// this formula returns at both walls. Throws std::invalid_argument if the circle
// misses the wall (|x_wall - xc| > R), or for a non-finite input or R <= 0.
ContactAngle contact_angle_vertical(const Circle& c, double x_wall, bool liquid_on_positive_x_side,
                                    bool upper_intersection);

}  // namespace dca::core
