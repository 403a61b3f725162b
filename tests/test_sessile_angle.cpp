// The sessile probe's macroscopic angle and its cap check on drops of known
// angle: a lattice cap cut from a circle that meets the wall at theta.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "core/probes/sessile_probe.hpp"

using namespace dca::core;

namespace {

// Liquid on an L0 lattice inside the circle of radius R that meets the wall
// y = 0 at theta (through the liquid), above the wall; interface particles
// (a lattice neighbour missing) get a kernel sum below the threshold.
Particles<2> lattice_cap(double theta_deg, double R, double L0) {
  const double th = theta_deg * std::numbers::pi / 180, yc = -R * std::cos(th);
  auto inside = [&](double x, double y) { return y > 0 && x * x + (y - yc) * (y - yc) < R * R; };
  Particles<2> p;
  const int n = static_cast<int>(std::ceil(R / L0)) + 2;
  for (int i = -n; i <= n; ++i)
    for (int j = 0; j <= 2 * n; ++j) {
      const double x = i * L0, y = (j + 0.5) * L0;
      if (!inside(x, y)) continue;
      p.add({x, y}, {0, 0}, 1.0, Phase::liquid);
      p.rho.back() = 1.0 / (L0 * L0);  // each particle holds one cell: area L0^2
      const bool edge = !inside(x + L0, y) || !inside(x - L0, y) || !inside(x, y + L0);
      p.ksum.back() = edge ? 0.5 : 1.0;
    }
  return p;
}

}  // namespace

TEST_CASE("cap_angle_deg: inverts the circular cap's area and height", "[sessile]") {
  const double R = 1e-3;
  for (double deg : {10.0, 45.0, 90.0, 120.0, 170.0}) {
    const double t = deg * std::numbers::pi / 180;
    const double h = R * (1 - std::cos(t)), area = R * R * (t - std::sin(t) * std::cos(t));
    CHECK(cap_angle_deg(area, h) == Approx(deg).margin(1e-8));
  }
  CHECK(std::isnan(cap_angle_deg(0.0, 1e-3)));
}

TEST_CASE("SessileProbe: the macroscopic angle of a lattice cap is its circle's", "[sessile]") {
  const double L0 = 2.5e-5, R = 1.2e-3;  // R = 48 L0
  SessileProbeSpec spec = with_defaults<SessileProbeSpec>();
  for (double theta : {50.0, 75.0, 100.0, 130.0}) {
    const Particles<2> p = lattice_cap(theta, R, L0);
    const SessileMeasurement m = measure_sessile(p, spec, L0, 0.0, 9 * L0);
    INFO("theta " << theta << " macro error '" << m.macro.error << "'");
    REQUIRE(m.macro.ok);
    // The fit sees particle centres, half a cell inside the surface: a
    // concentric circle, so the angle moves by about (L0/2R) cot(theta) rad.
    CHECK(m.macro.theta_deg == Approx(theta).margin(1.5));
    // The cap's height comes from the top particle, on the lattice: within
    // L0/2 of the circle's. Its bound is what that error in h does to the angle.
    const double t = theta * std::numbers::pi / 180;
    const double h = R * (1 - std::cos(t)), area = R * R * (t - std::sin(t) * std::cos(t));
    const double bound = std::abs(cap_angle_deg(area, h + 0.5 * L0) - theta);
    INFO("cap " << m.theta_cap << ", bound from h +- L0/2: " << bound);
    CHECK(m.theta_cap == Approx(theta).margin(bound + 0.5));
  }
}
