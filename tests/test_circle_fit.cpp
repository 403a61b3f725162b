// Contact-angle geometry (core/probes/circle_fit.hpp): synthetic sessile caps and
// slit menisci with known angles (docs/model.md "Analytic checks": cos(theta) =
// (y0 - yc) / R; slit R = w / (2 cos(theta))), with and without noise, the Kasa
// bias the geometric fit removes, and degenerate inputs.
//
// Noise is uniform in [-0.3 L0, 0.3 L0] on each coordinate of each point (variance
// 0.03 L0^2 per coordinate). A single noisy fit's angle error is then set by the
// data, not the method: the least-squares scatter sigma_LS (first-order
// covariance sigma^2 (J^T J)^-1 pushed through theta(yc, R)) is 0.15-0.9 degrees on
// whole caps of R = 30 L0 and 0.8-1.5 degrees on 20 L0 arcs with 40 points, so no
// unbiased estimator meets 0.5 degrees per fit there. The tests therefore hold the
// issue's 0.5 degree bound on the bias (mean over many fits), the per-fit error to
// 4 sigma_LS, and the scatter to sigma_LS (the fit is efficient).
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include "core/probes/circle_fit.hpp"

using dca::core::Circle;
using dca::core::contact_angle;
using dca::core::contact_angle_vertical;
using dca::core::fit_circle;
using dca::core::fit_circle_kasa;
using Pts = std::vector<Eigen::Vector2d>;

namespace {

constexpr double kL0 = 25e-6;
constexpr double kR = 30 * kL0;
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kNoise = 0.3 * kL0;
constexpr int kPoints = 40;
// Arc length fitted "near the triple line" (docs/model.md scene 2). 20 L0 is about 2/3 R
// and 2.7 h; a 10 L0 arc has twice the scatter (about 2 degrees), see the Kasa test.
constexpr double kNearArc = 20 * kL0;

// Sessile cap of angle theta on y = 0, centre (0, -R cos(theta)). n points evenly
// spaced along the arc from the right (or, mirrored, the left) contact line up to
// arc length `arc`, or the whole cap if that is shorter.
Pts cap(double theta_deg, double arc, bool right, double noise, std::mt19937* rng) {
  const double th = theta_deg * kDeg, yc = -kR * std::cos(th);
  const double phi_c = std::numbers::pi / 2 - th, span = std::min(arc / kR, 2 * th);
  std::uniform_real_distribution<double> u(-noise, noise);
  Pts p;
  for (int i = 0; i < kPoints; ++i) {
    const double phi = phi_c + span * i / (kPoints - 1);
    double x = kR * std::cos(phi), y = yc + kR * std::sin(phi);
    if (!right) x = -x;
    if (rng) x += u(*rng), y += u(*rng);
    p.emplace_back(x, y);
  }
  return p;
}

// First-order least-squares scatter of theta (degrees) for the cap `clean`:
// cov(xc, yc, R) = sigma^2 (J^T J)^-1 with J_i = (-(p_i - c)/R, -1), and
// dtheta = (dyc + cos(theta) dR) / (R sin(theta)) from cos(theta) = (y0 - yc)/R.
double sigma_ls(double theta_deg, const Pts& clean) {
  const double th = theta_deg * kDeg, yc = -kR * std::cos(th);
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (const auto& p : clean) {
    const Eigen::Vector3d J(-p.x() / kR, -(p.y() - yc) / kR, -1.0);
    H += J * J.transpose();
  }
  const Eigen::Vector3d g(0, 1 / (kR * std::sin(th)), std::cos(th) / (kR * std::sin(th)));
  const double var = kNoise * kNoise / 3.0;
  return std::sqrt(var * g.dot(H.ldlt().solve(g))) / kDeg;
}

double cap_error(const Circle& c, double theta_deg, bool right) {
  return contact_angle(c, 0.0, right).theta_deg - theta_deg;
}

}  // namespace

TEST_CASE("fit_circle: points on a circle are recovered exactly", "[circle]") {
  // Millimetre-scale coordinates far from the origin: the fit works on centred,
  // scaled points, so the offset costs no precision.
  const Circle truth{3.2e-3, -1.7e-3, 7.5e-4};
  Pts p;
  for (int i = 0; i < 12; ++i) {
    const double phi = 0.3 + 0.2 * i;
    p.emplace_back(truth.xc + truth.R * std::cos(phi), truth.yc + truth.R * std::sin(phi));
  }
  const auto f = fit_circle(p);
  CHECK(f.n == p.size());
  CHECK(f.circle.xc == Approx(truth.xc).margin(1e-12 * truth.R));
  CHECK(f.circle.yc == Approx(truth.yc).margin(1e-12 * truth.R));
  CHECK(f.circle.R == Approx(truth.R).epsilon(1e-12));
  CHECK(f.rms <= 1e-12 * truth.R);
  CHECK(f.iterations <= 5);  // Kasa is exact here; LM has nothing left to do
  const auto k = fit_circle_kasa(p);
  CHECK(k.R == Approx(truth.R).epsilon(1e-12));

  // Three points define the circle; a nearly flat but real arc (R = 1e4 x the
  // half-chord) is still a circle, not "collinear".
  const auto f3 = fit_circle({{1, 0}, {0, 1}, {-1, 0}});
  CHECK(f3.circle.R == Approx(1.0).epsilon(1e-14));
  CHECK(f3.circle.yc == Approx(0.0).margin(1e-14));
  Pts flat;
  const double big = 1e4;
  for (int i = 0; i < 20; ++i) {
    const double s =
        -1 + 2.0 * i / 19;  // arc length; -2 sin^2(s/2R) = cos(s/R) - 1 without cancellation
    flat.emplace_back(big * std::sin(s / big), -2 * big * std::pow(std::sin(s / (2 * big)), 2));
  }
  CHECK(fit_circle(flat).circle.R == Approx(big).epsilon(1e-6));
}

TEST_CASE("contact_angle: noise-free sessile caps from 15 to 165 degrees", "[circle]") {
  for (int t = 15; t <= 165; t += 15) {
    CAPTURE(t);
    const double xr = kR * std::sin(t * kDeg);
    SECTION("whole cap") {
      const auto f = fit_circle(cap(t, 1e9, true, 0, nullptr));
      const auto r = contact_angle(f.circle, 0.0, true);
      const auto l = contact_angle(f.circle, 0.0, false);
      CHECK(std::abs(r.theta_deg - t) < 1e-6);
      CHECK(std::abs(l.theta_deg - t) < 1e-6);
      CHECK(r.x_contact == Approx(xr).margin(1e-9 * kR));
      CHECK(l.x_contact == Approx(-xr).margin(1e-9 * kR));
      CHECK(r.right_side);
      CHECK_FALSE(l.right_side);
      CHECK(r.y_contact == 0.0);
    }
    SECTION("arcs near each contact line") {
      // Separate circles near the right and the left contact lines, as the probe
      // fits them; each side's intersection is the contact line of its own arc.
      for (double arc : {10 * kL0, kNearArc}) {
        CAPTURE(arc / kL0);
        const auto r = contact_angle(fit_circle(cap(t, arc, true, 0, nullptr)).circle, 0.0, true);
        const auto l = contact_angle(fit_circle(cap(t, arc, false, 0, nullptr)).circle, 0.0, false);
        CHECK(std::abs(r.theta_deg - t) < 1e-6);
        CHECK(std::abs(l.theta_deg - t) < 1e-6);
        CHECK(r.x_contact == Approx(xr).margin(1e-9 * kR));
        CHECK(l.x_contact == Approx(-xr).margin(1e-9 * kR));
      }
    }
  }
}

TEST_CASE("contact_angle: analytic caps, pendant side and tangency", "[circle]") {
  // cos(theta) = (y0 - yc) / R: centre below the wall is hydrophilic.
  CHECK(contact_angle({0, -0.5, 1}, 0, true).theta_deg == Approx(60).epsilon(1e-14));
  CHECK(contact_angle({0, 0.5, 1}, 0, true).theta_deg == Approx(120).epsilon(1e-14));
  CHECK(contact_angle({2, 1, 1}, 1, true).theta_deg == Approx(90).epsilon(1e-14));
  CHECK(contact_angle({2, 1, 1}, 1, true).x_contact == Approx(3).epsilon(1e-14));
  // A pendant cap under the ceiling y = 1 is the sessile cap reflected in y.
  const auto p = contact_angle({0, 1.5, 1}, 1, false, -1);
  CHECK(p.theta_deg == Approx(60).epsilon(1e-14));
  CHECK(p.x_contact == Approx(-std::sqrt(0.75)).epsilon(1e-14));
  // Tangent circles are 0 / 180 degree limits, not misses.
  CHECK(contact_angle({0, -1, 1}, 0, true).theta_deg == Approx(0).margin(1e-12));
  CHECK(contact_angle({0, 1, 1}, 0, true).theta_deg == Approx(180).epsilon(1e-14));
}

TEST_CASE("contact_angle: noisy sessile caps, one fit each, fixed seed", "[circle]") {
  for (int t = 15; t <= 165; t += 15) {
    for (double arc : {1e9, kNearArc}) {
      std::mt19937 rng(20240521 + t);
      const auto f = fit_circle(cap(t, arc, true, kNoise, &rng));
      const double err = cap_error(f.circle, t, true);
      const double s = sigma_ls(t, cap(t, arc, true, 0, nullptr));
      CAPTURE(t, arc / kL0, err, s, f.iterations);
      CHECK(std::abs(err) <= 4 * s);
      CHECK(f.iterations < 100);
      // The rms residual is the noise's normal component, sqrt(0.03) L0 = 0.17 L0,
      // less the 3 fitted degrees of freedom.
      CHECK(f.rms == Approx(std::sqrt(0.03 * (kPoints - 3.0) / kPoints) * kL0).epsilon(0.3));
    }
  }
}

TEST_CASE("contact_angle: noisy sessile caps are unbiased at the least-squares floor", "[circle]") {
  constexpr int kTrials = 400;
  for (int t = 15; t <= 165; t += 15) {
    for (double arc : {1e9, kNearArc}) {
      double sum = 0, sum2 = 0;
      int worst_it = 0;
      for (int s = 0; s < kTrials; ++s) {
        std::mt19937 rng(1000 + s);
        const auto f = fit_circle(cap(t, arc, true, kNoise, &rng));
        const double e = cap_error(f.circle, t, true);
        sum += e, sum2 += e * e;
        worst_it = std::max(worst_it, f.iterations);
      }
      const double bias = sum / kTrials, rms = std::sqrt(sum2 / kTrials);
      const double floor = sigma_ls(t, cap(t, arc, true, 0, nullptr));
      CAPTURE(t, arc / kL0, bias, rms, floor, worst_it);
      CHECK(std::abs(bias) < 0.5);  // the bound, on the systematic part
      CHECK(rms < 1.1 * floor);     // measured 0.97-1.03 x the first-order floor
      CHECK(worst_it < 100);
    }
  }
}

TEST_CASE("fit_circle: the geometric refinement removes the Kasa bias on a short noisy arc",
          "[circle]") {
  // docs/model.md: Kasa read 44 degrees where the geometric fit read 61-65 on short SPH
  // menisci. Here a 10 L0 arc at 60 degrees: Kasa's radius shrinks and its angle
  // reads ~15 degrees high.
  const double t = 60;
  {
    std::mt19937 rng(20240521);
    const auto p = cap(t, 10 * kL0, true, kNoise, &rng);
    const double e_kasa = std::abs(cap_error(fit_circle_kasa(p), t, true));
    const double e_geo = std::abs(cap_error(fit_circle(p).circle, t, true));
    CAPTURE(e_kasa, e_geo);
    CHECK(e_geo < e_kasa);
  }
  double kasa_sum = 0, geo_sum = 0, kasa_abs = 0, geo_abs = 0;
  constexpr int kTrials = 200;
  for (int s = 0; s < kTrials; ++s) {
    std::mt19937 rng(5000 + s);
    const auto p = cap(t, 10 * kL0, true, kNoise, &rng);
    const double ek = cap_error(fit_circle_kasa(p), t, true);
    const double eg = cap_error(fit_circle(p).circle, t, true);
    kasa_sum += ek, geo_sum += eg, kasa_abs += std::abs(ek), geo_abs += std::abs(eg);
  }
  CAPTURE(kasa_sum / kTrials, geo_sum / kTrials, kasa_abs / kTrials, geo_abs / kTrials);
  CHECK(kasa_sum / kTrials > 5.0);           // measured +14.9
  CHECK(std::abs(geo_sum / kTrials) < 0.5);  // measured -0.15
  CHECK(geo_abs < 0.25 * kasa_abs);
}

TEST_CASE("contact_angle_vertical: slit meniscus of radius w / (2 cos theta)", "[circle]") {
  // docs/model.md scene 3: liquid 1.2 mm = 48 L0 wide between walls at x = 0 and x = w,
  // liquid below the meniscus, contact lines at y = 0. theta < 90: concave, centre
  // above, contact at the lower intersection; theta > 90: convex, centre below,
  // upper intersection. 90 degrees is a flat meniscus: no circle.
  const double w = 48 * kL0;
  for (int t = 15; t <= 165; t += 15) {
    if (t == 90) continue;
    CAPTURE(t);
    const double c = std::cos(t * kDeg), R = w / (2 * std::abs(c));
    const bool convex = t > 90;
    const double yc = convex ? -R * std::sin(t * kDeg) : R * std::sin(t * kDeg);
    const Circle circ{w / 2, yc, R};
    const auto left = contact_angle_vertical(circ, 0, true, convex);
    const auto right = contact_angle_vertical(circ, w, false, convex);
    CHECK(left.theta_deg == Approx(t).epsilon(1e-12));
    CHECK(right.theta_deg == Approx(t).epsilon(1e-12));
    CHECK(left.y_contact == Approx(0).margin(1e-12 * R));
    CHECK(left.x_contact == 0.0);
    CHECK_FALSE(left.right_side);
    CHECK(right.right_side);
    // The other intersection of the same circle with the same wall bounds the
    // liquid from the other side: the supplement.
    CHECK(contact_angle_vertical(circ, 0, true, !convex).theta_deg ==
          Approx(180 - t).epsilon(1e-12));

    // Fitted, as the probe will: points on the meniscus excluding the first three
    // liquid layers (3 L0) next to each wall.
    Pts p;
    for (int i = 0; i < kPoints; ++i) {
      const double x = 3 * kL0 + (w - 6 * kL0) * i / (kPoints - 1);
      const double dy = std::sqrt(R * R - (x - w / 2) * (x - w / 2));
      p.emplace_back(x, convex ? yc + dy : yc - dy);
    }
    const auto f = fit_circle(p);
    CHECK(std::abs(contact_angle_vertical(f.circle, 0, true, convex).theta_deg - t) < 1e-6);
    CHECK(std::abs(contact_angle_vertical(f.circle, w, false, convex).theta_deg - t) < 1e-6);

    // Noisy: unbiased at both walls (measured |bias| <= 0.03, scatter 0.56-1.55 deg).
    double sum = 0;
    constexpr int kTrials = 200;
    for (int s = 0; s < kTrials; ++s) {
      std::mt19937 rng(7000 + s);
      std::uniform_real_distribution<double> u(-kNoise, kNoise);
      Pts q = p;
      for (auto& pt : q) pt += Eigen::Vector2d(u(rng), u(rng));
      const auto g = fit_circle(q);
      // Which intersection is the contact line follows from the fit: centre below
      // the meniscus (y ~ 0 here) means convex.
      const bool up = g.circle.yc < 0;
      sum += contact_angle_vertical(g.circle, 0, true, up).theta_deg - t;
      sum += contact_angle_vertical(g.circle, w, false, up).theta_deg - t;
    }
    CHECK(std::abs(sum / (2 * kTrials)) < 0.5);
  }
}

TEST_CASE("fit_circle: degenerate inputs throw invalid_argument", "[circle]") {
  using Catch::Contains;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  SECTION("fewer than 3 points") {
    CHECK_THROWS_WITH(fit_circle({}), Contains("at least 3 points"));
    CHECK_THROWS_AS(fit_circle({{0, 0}, {1, 1}}), std::invalid_argument);
    CHECK_THROWS_AS(fit_circle_kasa({{0, 0}, {1, 1}}), std::invalid_argument);
  }
  SECTION("non-finite coordinates") {
    CHECK_THROWS_WITH(fit_circle({{1, 0}, {0, nan}, {-1, 0}}), Contains("non-finite"));
    CHECK_THROWS_AS(fit_circle({{1, 0}, {inf, 1}, {-1, 0}}), std::invalid_argument);
  }
  SECTION("collinear points") {
    Pts line, sloped;
    for (int i = 0; i < 10; ++i) line.emplace_back(i * kL0, 2e-3);
    for (int i = 0; i < 10; ++i) sloped.emplace_back(1e-3 + i * kL0, 3 * i * kL0);
    CHECK_THROWS_WITH(fit_circle(line), Contains("collinear"));
    CHECK_THROWS_WITH(fit_circle(sloped), Contains("collinear"));
    CHECK_THROWS_AS(fit_circle_kasa(line), std::invalid_argument);
    // Nearly collinear: an arc of radius 1e8 x its half-chord is refused.
    Pts flat;
    for (int i = 0; i < 20; ++i) {
      const double s = -1 + 2.0 * i / 19, big = 1e8;
      flat.emplace_back(big * std::sin(s / big), -2 * big * std::pow(std::sin(s / (2 * big)), 2));
    }
    CHECK_THROWS_WITH(fit_circle(flat), Contains("nearly collinear"));
  }
  SECTION("coincident points") {
    CHECK_THROWS_AS(fit_circle({{1, 1}, {1, 1}, {1, 1}}), std::invalid_argument);
    CHECK_THROWS_AS(fit_circle({{1, 1}, {1, 1}, {2, 3}}), std::invalid_argument);
  }
}

TEST_CASE("contact_angle: a circle that misses the wall or bad input throws", "[circle]") {
  using Catch::Contains;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(contact_angle({0, 2, 1}, 0, true), Contains("does not meet the wall"));
  CHECK_THROWS_AS(contact_angle({0, -1.5, 1}, 0, false), std::invalid_argument);
  CHECK_THROWS_WITH(contact_angle_vertical({0, 0, 1}, 1.01, true, true),
                    Contains("does not meet the wall"));
  CHECK_THROWS_AS(contact_angle_vertical({0, 0, 1}, -2, false, false), std::invalid_argument);
  CHECK_THROWS_AS(contact_angle({0, 0, 0}, 0, true), std::invalid_argument);
  CHECK_THROWS_AS(contact_angle({0, 0, -1}, 0, true), std::invalid_argument);
  CHECK_THROWS_AS(contact_angle({0, nan, 1}, 0, true), std::invalid_argument);
  CHECK_THROWS_AS(contact_angle({0, 0, 1}, nan, true), std::invalid_argument);
  CHECK_THROWS_AS(contact_angle({0, 0, 1}, 0, true, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(contact_angle_vertical({nan, 0, 1}, 0, true, true), std::invalid_argument);
  CHECK_THROWS_AS(contact_angle_vertical({0, 0, 1}, nan, true, true), std::invalid_argument);
}
