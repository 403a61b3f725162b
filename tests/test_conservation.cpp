// Conservation and rest-state checks on the SPH force sums (docs/design.md, Tests):
// pair forces conserve momentum to round-off; a lattice at rest has no interior
// force; a pressure-only block released from rest stays local and bounded.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "core/forces/pair_force.hpp"
#include "core/kernels.hpp"
#include "core/params.hpp"
#include "core/scene.hpp"
#include "core/simulation.hpp"

using dca::core::Block;
using dca::core::PairForce;
using dca::core::PairLaw;
using dca::core::Scene;
using dca::core::Simulation;

namespace {

Scene block_scene(int nx, int ny) {
  Scene s;
  s.name = "test_block";
  s.forces.pressure = dca::core::Pressure{};
  Block b;
  b.cells = {nx, ny, 1};
  s.blocks.push_back(b);
  s.threads = 1;  // small blocks: a second thread only adds contention on a busy machine
  return s;
}

struct Sums {
  double p_net, p_abs;  // |sum m a|, sum m |a|
  double l_net, l_abs;  // |sum m (x - xc) x a|, sum m |x - xc| |a|
};

Sums momentum_sums(const dca::core::Particles<2>& p) {
  dca::core::Vec<2> xc = dca::core::Vec<2>::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) xc += p.x[i];
  xc /= static_cast<double>(p.size());
  dca::core::Vec<2> net = dca::core::Vec<2>::Zero();
  double abs = 0, lnet = 0, labs = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    net += p.m[i] * p.a[i];
    abs += p.m[i] * p.a[i].norm();
    const dca::core::Vec<2> r = p.x[i] - xc;
    lnet += p.m[i] * (r[0] * p.a[i][1] - r[1] * p.a[i][0]);
    labs += p.m[i] * r.norm() * p.a[i].norm();
  }
  return {net.norm(), abs, std::abs(lnet), labs};
}

template <class Law>
PairLaw default_law() {
  return dca::core::with_defaults<Law>();
}

}  // namespace

TEST_CASE("Forces: pressure, viscosity and each pair law conserve momentum to round-off",
          "[conservation]") {
  struct Case {
    std::string name;
    bool pressure, viscosity;
    PairLaw law;
  };
  const Case cases[] = {
      {"pressure only", true, false, dca::core::NoPairForce{}},
      {"pressure + viscosity", true, true, dca::core::NoPairForce{}},
      {"tartakovsky_panchenko", true, true, default_law<dca::core::TartakovskyPanchenko>()},
      {"paper_potential", true, true, default_law<dca::core::PaperPotential>()},
      {"liu_meakin_huang", true, true, default_law<dca::core::LiuMeakinHuang>()},
      {"tartakovsky_panchenko alone", false, false, default_law<dca::core::TartakovskyPanchenko>()},
  };
  for (const auto& c : cases) {
    CAPTURE(c.name);
    // A 24 x 24 liquid cluster, jittered by up to 0.3 L0 and given random
    // velocities of up to 0.2 m/s, so that every pair term is non-zero and the
    // viscosity acts on approaching pairs.
    Scene s = block_scene(24, 24);
    s.forces.pressure =
        c.pressure ? std::optional<dca::core::Pressure>(dca::core::Pressure{}) : std::nullopt;
    if (c.viscosity)
      s.forces.artificial_viscosity = dca::core::with_defaults<dca::core::ArtificialViscosity>();
    if (c.law.index() != 0) s.forces.pair_force = PairForce{c.law, {5.42e-4, 5.69e-4}};
    Simulation<2> sim(s);
    auto& p = sim.particles();
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const double L0 = s.resolution.L0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      p.x[i] += 0.3 * L0 * dca::core::Vec<2>(u(rng), u(rng));
      p.v[i] = 0.2 * dca::core::Vec<2>(u(rng), u(rng));
    }
    sim.refresh();
    const Sums sm = momentum_sums(p);
    CAPTURE(sm.p_net, sm.p_abs, sm.l_net, sm.l_abs);
    REQUIRE(sm.p_abs > 0);
    // Every pair term enters a_i and a_j with opposite signs, computed from the same
    // operands (pressure: P_i/rho_i^2 + P_j/rho_j^2 in either order; viscosity:
    // Pi_ij symmetric; pair law: f(r) of the same r), so the net is round-off: about
    // eps = 1.1e-16 per term times sqrt(#terms ~ 1.5e5) times the ratio of the pair
    // terms to the net |a_i| (< 10^2 here) ~ 4e-12 at worst; typically far less.
    // 1e-12 of sum m|a| is the criterion.
    CHECK(sm.p_net <= 1e-12 * sm.p_abs);
    // Every force is central (along x_ij), so angular momentum is conserved too,
    // with the same round-off budget.
    CHECK(sm.l_net <= 1e-12 * sm.l_abs);
  }
}

namespace {

struct RestState {
  std::size_t n_interior = 0, n_outer = 0, inward = 0;
  double a_interior = 0, a_edge = 0, rho_int_min = 1e300, rho_int_max = 0, p_interior = 0;
};

// Classifies the particles of an n x n block by their distance d from the nearest
// edge: interior d >= 2 r_c, outermost layer d < L0.
RestState rest_state(const Simulation<2>& sim, int n) {
  const auto& s = sim.scene();
  const auto& p = sim.particles();
  const double L0 = s.resolution.L0, rc = s.kernel.cutoff_over_h * s.resolution.h(), side = n * L0;
  const dca::core::Vec<2> centre(0.5 * side, 0.5 * side);
  RestState r;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double d = std::min({p.x[i][0], p.x[i][1], side - p.x[i][0], side - p.x[i][1]});
    if (d >= 2 * rc) {
      ++r.n_interior;
      r.a_interior = std::max(r.a_interior, p.a[i].norm());
      r.rho_int_min = std::min(r.rho_int_min, p.rho[i]);
      r.rho_int_max = std::max(r.rho_int_max, p.rho[i]);
      r.p_interior = std::max(r.p_interior, std::abs(p.p[i]));
    }
    r.a_edge = std::max(r.a_edge, p.a[i].norm());
    if (d < L0) {
      ++r.n_outer;
      r.inward += p.a[i].dot(centre - p.x[i]) > 0;
    }
  }
  return r;
}

}  // namespace

TEST_CASE("Simulation: a lattice block at rest has no force in its interior", "[conservation]") {
  // 50 x 50 liquid block, pressure only, at rest on its initial lattice. A particle
  // whose distance from every edge is at least 2 r_c sees a full, point-symmetric
  // lattice of neighbours that all have the same summation density (their own
  // neighbourhoods are complete too), so its pressure force cancels by symmetry.
  // The edge has a density deficit, negative pressure and a large force pulling
  // it inward (the block is under tension at its surface).
  //
  // The cut-off is set to 3.05 h here so that no lattice shell lies on it: at the
  // default 3 h = 9 L0 the (+-9, 0), (0, +-9) neighbours sit exactly at r_c, and
  // whether r^2 < r_c^2 holds for them is decided by the last bit of r^2, which
  // differs from particle to particle (see the second section).
  SECTION("cut-off off the lattice shells: cancellation to round-off") {
    Scene s = block_scene(50, 50);
    s.kernel.cutoff_over_h = 3.05;  // r_c^2 = 83.72 L0^2, not a sum of two squares
    Simulation<2> sim(s);
    const RestState r = rest_state(sim, 50);
    CAPTURE(r.n_interior, r.a_interior, r.a_edge, r.rho_int_min, r.rho_int_max);
    REQUIRE(r.n_interior == 14 * 14);  // d = (k + 1/2) L0 >= 2 r_c = 18.3 L0
    // The edge force is of order |P_edge| / (rho0 h) with |P_edge| ~ 10^2..10^3 Pa:
    // at least 10^3 m/s^2.
    CHECK(r.a_edge > 1e3);
    // Interior: symmetry cancellation up to round-off on positions (k + 1/2) L0
    // that are not exact binary fractions; the sum of |terms| is ~|P| / (rho0 h)
    // ~ 10 m/s^2 with |P| ~ 1 Pa, so round-off is < 1e-12 m/s^2. A ratio of 1e-10
    // to the edge force leaves a wide margin and still fails for any asymmetry.
    CHECK(r.a_interior <= 1e-10 * r.a_edge);
    // Interior densities agree to round-off (~250 terms, 1e-16 each).
    CHECK(r.rho_int_max - r.rho_int_min <= 1e-13 * r.rho_int_max);
    // Surface tension of the density deficit: the outer layer is pulled inward.
    CHECK(r.inward == r.n_outer);
  }
  SECTION("default 3h cut-off: the r = r_c shell is counted by rounding") {
    Scene s = block_scene(50, 50);
    Simulation<2> sim(s);
    const RestState r = rest_state(sim, 50);
    const double L0 = s.resolution.L0, h = s.resolution.h(), rho0 = s.material.rho0,
                 c = s.material.sound_speed;
    const double m = rho0 * L0 * L0, rc = 3 * h;
    const dca::core::GaussianKernel<2> k{h, 3.0};
    const double mw_rc = m * k.w(rc * rc), mgw_rc = m * std::abs(k.dwdr_over_r(rc * rc)) * rc;
    CAPTURE(r.n_interior, r.a_interior, r.a_edge, r.rho_int_min, r.rho_int_max, mw_rc);
    REQUIRE(r.n_interior == 14 * 14);
    // Densities differ at most by the four shell points, m W(r_c) each.
    CHECK(r.rho_int_max - r.rho_int_min <= 4 * mw_rc * (1 + 1e-6));
    // Bound on the spurious interior force. A density scatter d_rho gives a pressure
    // scatter c^2 d_rho (Tait, linearised at rho0), acting through
    // sum_j m |grad W_ij| = rho0 int |W'| dA = rho0 sqrt(pi) / h; plus the four
    // shell pairs themselves, each at most 2 |P| / rho^2 * m |grad W(r_c)|.
    const double bound = c * c * 4 * mw_rc * std::sqrt(std::numbers::pi) / h / rho0 +
                         4 * 2 * r.p_interior / (0.99 * rho0 * 0.99 * rho0) * mgw_rc;
    CAPTURE(bound);
    CHECK(r.a_interior <= bound);
    CHECK(r.a_interior <= 1e-4 * r.a_edge);  // still tiny compared with the edge
  }
}

TEST_CASE("Simulation: a pressure-only block released from rest moves only near its edge",
          "[conservation]") {
  // Domain of dependence: a_i depends on positions within 2 r_c (density, then its
  // gradient), so after one kick-drift-kick step from rest (v_1 = (a_0 + a_1) dt/2)
  // a particle farther than 4 r_c from every edge is exactly at rest up to
  // round-off, while the edge moves. 80 x 80 block, r_c = 3.05 h (off the lattice
  // shells, see above): the core beyond 4 r_c = 36.6 L0 is 6 x 6 particles.
  Scene s = block_scene(80, 80);
  s.kernel.cutoff_over_h = 3.05;
  Simulation<2> sim(s);
  REQUIRE(sim.step());
  const auto& p = sim.particles();
  const double L0 = s.resolution.L0, rc = 3.05 * s.resolution.h(), side = 80 * L0;
  double v_core = 0, v_max = 0;
  std::size_t n_core = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double d = std::min({p.x[i][0], p.x[i][1], side - p.x[i][0], side - p.x[i][1]});
    if (d > 4 * rc) ++n_core, v_core = std::max(v_core, p.v[i].norm());
    v_max = std::max(v_max, p.v[i].norm());
  }
  CAPTURE(n_core, v_core, v_max, sim.dt());
  REQUIRE(n_core == 36);
  CHECK(v_max > 1e-3);  // the edge accelerates at >= 1e3 m/s^2 for dt ~ 6e-6 s
  // Round-off only: interior |a| < 1e-10 of the edge's (previous test).
  CHECK(v_core <= 1e-9 * v_max);
}

namespace {

// Total energy per unit depth: kinetic plus the Tait internal energy
// e(rho) = (c^2/chi) [ (rho/rho0)^{chi-1}/(chi-1) + rho0/rho - chi/(chi-1) ],
// the integral of de/drho = P/rho^2 with e(rho0) = 0 (so e >= 0).
double total_energy(const Simulation<2>& sim, double& kinetic) {
  const auto& mat = sim.scene().material;
  const double c = mat.sound_speed, chi = mat.chi, rho0 = mat.rho0;
  const auto& p = sim.particles();
  double internal = 0;
  kinetic = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double x = p.rho[i] / rho0;
    internal += p.m[i] * c * c / chi * (std::pow(x, chi - 1) / (chi - 1) + 1 / x - chi / (chi - 1));
    kinetic += 0.5 * p.m[i] * p.v[i].squaredNorm();
  }
  return internal + kinetic;
}

struct EnergyRun {
  double e0, max_err, ke_max, v_max;
};

EnergyRun run_energy(double cfl_sound) {
  Scene s = block_scene(30, 30);
  s.time.cfl_sound = cfl_sound;
  Simulation<2> sim(s);
  double ke = 0;
  EnergyRun r{total_energy(sim, ke), 0, 0, 0};
  while (sim.time() < 4e-4) {  // sound crosses the 0.75 mm block about 1.6 times
    REQUIRE(sim.step());
    const double e = total_energy(sim, ke);
    r.max_err = std::max(r.max_err, std::abs(e - r.e0));
    r.ke_max = std::max(r.ke_max, ke);
    for (const auto& v : sim.particles().v) r.v_max = std::max(r.v_max, v.norm());
  }
  return r;
}

}  // namespace

TEST_CASE("Simulation: a pressure-only block released from rest conserves energy",
          "[conservation]") {
  // A 30 x 30 block, pressure only, no viscosity, no pair force, at rest. Its edge
  // is under tension (density deficit) and it contracts and rings. With summation
  // density, the symmetric pressure force is the Euler-Lagrange force of
  // L = sum m v^2/2 - sum m e(rho_i), so E = KE + sum m e(rho) is conserved, and the
  // kick-drift-kick integrator is symplectic: its energy error stays bounded, of
  // order (omega dt)^2 / 4 of the energy exchanged, with omega ~ c / h the fastest
  // acoustic mode the Gaussian kernel carries (its transform is exp(-k^2 h^2 / 4)).
  // At cfl_sound = 0.25, omega dt = 0.25, so |E - E0| <= 0.25^2 / 4 = 1.6% of E0.
  //
  // A per-particle speed bound follows: m v^2 / 2 <= E, v <= sqrt(2 E (1 + 1.6%) / m).
  // (A 1D Riemann-invariant bound, 2 c / (chi - 1) = 1 m/s, does not hold: the
  // corner particles, at 36% of rho0, are pulled in along the diagonals at
  // about 2.3 m/s.)
  const EnergyRun r = run_energy(0.25);
  const double m = 997.0 * 2.5e-5 * 2.5e-5;
  CAPTURE(r.e0, r.max_err, r.ke_max, r.v_max);
  CHECK(r.ke_max > 0.5 * r.e0);  // the test is not trivial: most energy is exchanged
  CHECK(r.max_err <= 0.016 * r.e0);
  CHECK(r.v_max <= std::sqrt(2 * r.e0 * 1.016 / m));
  // Second order: halving dt divides the error by ~4. Ask for > 2.5: the cut-off's
  // jump in W (pairs crossing r_c change sum m e(rho) without a force doing work)
  // adds a dt-independent part.
  const EnergyRun r2 = run_energy(0.125);
  CAPTURE(r2.max_err);
  CHECK(r.max_err / r2.max_err > 2.5);
}
