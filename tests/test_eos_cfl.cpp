// Tait equation of state and CFL time-step limits against hand calculations
// (docs/model.md "Equations": Eq. 5 and the time-step rules).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "core/forces/tait_eos.hpp"
#include "core/params.hpp"
#include "core/scene.hpp"
#include "core/simulation.hpp"

using dca::core::Scene;
using dca::core::Simulation;
using dca::core::TaitEos;

namespace {

Scene lattice_scene(int n) {
  Scene s;
  s.name = "test_lattice";
  s.forces.pressure = dca::core::Pressure{};
  dca::core::Block b;
  b.cells = {n, n, 1};
  s.blocks.push_back(b);
  s.threads = 1;  // small blocks: a second thread only adds contention on a busy machine
  return s;
}

double max_norm(const std::vector<dca::core::Vec<2>>& v) {
  double m = 0;
  for (const auto& x : v) m = std::max(m, x.norm());
  return m;
}

}  // namespace

TEST_CASE("TaitEos: pressure matches Eq. 5 by hand", "[eos]") {
  const double rho0 = 997.0, c = 3.0;
  const TaitEos eos{rho0, c, 7.0};
  // Stiffness c^2 rho0 / chi = 9 * 997 / 7 = 1281.857... Pa (exact up to one rounding).
  CHECK(eos.stiffness() == Approx(9.0 * 997.0 / 7.0).epsilon(1e-15));
  CHECK(eos.pressure(rho0) == 0.0);
  // rho = 1.01 rho0: P = c^2 rho0 / 7 (1.01^7 - 1). The engine's
  // multiply chain and pow() differ by a few ulp in 1.01^7; subtracting 1 amplifies
  // the relative error by 1.01^7 / (1.01^7 - 1) ~ 14.7, so agreement to 1e-13.
  const double p101 = c * c * rho0 / 7.0 * (std::pow(1.01, 7) - 1.0);
  CHECK(eos.pressure(1.01 * rho0) == Approx(p101).epsilon(1e-13));
  // By hand: 1.01^7 = 1.0721353521, 1281.857 * 0.0721353521 = 92.4672 Pa (6 digits).
  CHECK(p101 == Approx(92.4672).epsilon(1e-5));
  // Tension below rho0, bounded by -c^2 rho0 / chi as rho -> 0.
  CHECK(eos.pressure(0.99 * rho0) ==
        Approx(c * c * rho0 / 7.0 * (std::pow(0.99, 7) - 1.0)).epsilon(1e-13));
  CHECK(eos.pressure(0.99 * rho0) < 0.0);
  CHECK(eos.pressure(1e-12 * rho0) == Approx(-eos.stiffness()).epsilon(1e-12));
  // Linearised: dP/drho = c^2 at rho0 (central difference, relative step 1e-6:
  // truncation (chi - 1) * 1e-12 / 6 relative, round-off 1e-16 / 1e-6).
  const double d = 1e-6 * rho0;
  CHECK((eos.pressure(rho0 + d) - eos.pressure(rho0 - d)) / (2 * d) == Approx(c * c).epsilon(1e-8));
}

TEST_CASE("TaitEos: a non-integer exponent uses the general power", "[eos]") {
  const TaitEos eos{1000.0, 10.0, 7.5};
  // The pow() branch: one rounding in pow, amplified by x^chi / (x^chi - 1) ~ 14 at x = 1.01.
  CHECK(eos.pressure(1010.0) ==
        Approx(100.0 * 1000.0 / 7.5 * (std::pow(1.01, 7.5) - 1.0)).epsilon(1e-13));
  CHECK(eos.pressure(1000.0) == 0.0);
}

TEST_CASE("Simulation: CFL sound and viscous limits of a lattice at rest", "[cfl]") {
  // At rest v_max = 0, so dt_sound = cfl_sound h / c = 0.25 * 7.5e-5 / 3 = 6.25e-6 s,
  // and the Monaghan viscosity (alpha = 1) has nu = alpha h c / 8, so
  // dt_viscous = 0.125 h^2 / nu = h / (alpha c) = 2.5e-5 s. Closed forms: 1e-14.
  Scene s = lattice_scene(12);
  s.forces.artificial_viscosity = dca::core::with_defaults<dca::core::ArtificialViscosity>();
  Simulation<2> sim(s);
  const double h = s.resolution.h(), c = s.material.sound_speed;
  const auto lim = sim.dt_limits();
  CHECK(lim.sound == Approx(0.25 * h / c).epsilon(1e-14));
  CHECK(lim.sound == Approx(6.25e-6).epsilon(1e-14));
  CHECK(lim.viscous == Approx(h / c).epsilon(1e-14));
  CHECK(lim.viscous == Approx(2.5e-5).epsilon(1e-14));
  // Without viscosity there is no viscous limit.
  Scene s2 = lattice_scene(12);
  Simulation<2> sim2(s2);
  CHECK(std::isinf(sim2.dt_limits().viscous));
}

TEST_CASE("Simulation: CFL limits after a step follow the current v_max and a_max", "[cfl]") {
  Scene s = lattice_scene(20);
  s.forces.artificial_viscosity = dca::core::with_defaults<dca::core::ArtificialViscosity>();
  Simulation<2> sim(s);
  REQUIRE(sim.step());
  REQUIRE(sim.step());
  const double h = s.resolution.h(), c = s.material.sound_speed;
  const double vmax = max_norm(sim.particles().v), amax = max_norm(sim.particles().a);
  REQUIRE(vmax > 0);
  REQUIRE(amax > 0);
  const auto lim = sim.dt_limits();
  // The rules of docs/model.md with the state the step left: closed forms, 1e-13
  // (sqrt and the max over the same numbers).
  CHECK(lim.sound == Approx(0.25 * h / (c + vmax)).epsilon(1e-13));
  CHECK(lim.force == Approx(0.25 * std::sqrt(h / amax)).epsilon(1e-13));
  CHECK(lim.viscous == Approx(h / c).epsilon(1e-13));
  CHECK(lim.min() == std::min({lim.sound, lim.force, lim.viscous}));
}

// Regression test for a bug fixed in the engine (the text says how it was): Simulation's
// constructor evaluates the initial accelerations (refresh()) but never updates v_max_ / a_max_
// (only check_state() does, inside step()), so right after construction dt_limits() reports force =
// inf. Consequences: the constructor's fixed-dt check ignores the force limit, and the first
// adaptive step uses the sound limit only.
TEST_CASE("Simulation: dt_limits after construction include the force limit", "[cfl]") {
  Scene s = lattice_scene(20);
  Simulation<2> sim(s);
  const double amax = max_norm(sim.particles().a);
  REQUIRE(amax > 1e3);  // the block's edge is under tension at rest
  // 0.25 sqrt(h / a_max) from the accelerations the constructor computed; 1e-13.
  CHECK(sim.dt_limits().force == Approx(0.25 * std::sqrt(s.resolution.h() / amax)).epsilon(1e-13));
}

TEST_CASE("Simulation: the first adaptive step respects the force limit", "[cfl]") {
  // The quick free droplet's setting: 30 x 30, pressure, viscosity and the default
  // Tartakovsky-Panchenko law at alpha1 = 5.42e-4 J. Its initial a_max (~3e5 m/s^2
  // at the corners) makes the force limit 0.25 sqrt(h / a_max) ~ 3.8e-6 s, below
  // the sound limit 6.25e-6 s; the first step must not exceed it (1e-12 relative
  // for the rounding of the comparison).
  Scene s = lattice_scene(30);
  s.forces.artificial_viscosity = dca::core::with_defaults<dca::core::ArtificialViscosity>();
  s.forces.pair_force = dca::core::PairForce{
      dca::core::with_defaults<dca::core::TartakovskyPanchenko>(), {5.42e-4, 5.69e-4}};
  Simulation<2> sim(s);
  const double amax0 = max_norm(sim.particles().a);
  const double force_limit = 0.25 * std::sqrt(s.resolution.h() / amax0);
  REQUIRE(force_limit < 0.25 * s.resolution.h() / s.material.sound_speed);
  REQUIRE(sim.step());
  CAPTURE(amax0, force_limit, sim.dt());
  CHECK(sim.dt() <= force_limit * (1 + 1e-12));
}

TEST_CASE("Simulation: a run reports which CFL limit set its steps", "[cfl]") {
  // The quick droplet's lattice starts under the force limit (above); the
  // fractions of adaptive steps per limit add up to one, the mean dt lies
  // between the extremes, and a fixed dt reports no fractions.
  Scene s = lattice_scene(30);
  s.forces.artificial_viscosity = dca::core::with_defaults<dca::core::ArtificialViscosity>();
  s.forces.pair_force = dca::core::PairForce{
      dca::core::with_defaults<dca::core::TartakovskyPanchenko>(), {5.42e-4, 5.69e-4}};
  s.time.t_max = 2e-4;
  const auto r = Simulation<2>(s).run();
  const auto& m = r.summary;
  REQUIRE(m.count("dt_bound_force") == 1);
  CHECK(m.at("dt_bound_sound") + m.at("dt_bound_force") + m.at("dt_bound_viscous") ==
        Approx(1.0).epsilon(1e-12));
  CHECK(m.at("dt_bound_force") > 0);
  CHECK(m.at("mean_dt") >= m.at("min_dt"));
  CHECK(m.at("mean_dt") <= m.at("max_dt"));
  s.time.dt = 1e-6;
  const auto f = Simulation<2>(s).run();
  CHECK(f.summary.count("dt_bound_force") == 0);
  CHECK(f.summary.at("mean_dt") == Approx(1e-6).epsilon(1e-9));
}
