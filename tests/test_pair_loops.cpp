// The vectorised pair loops (core/pair_loops_impl.hpp) against a plain scalar
// brute-force sum over all pairs written from the equations (pressure Eq. 9,
// Monaghan Eqs. 10-12, Morris viscosity, pair force, wall repulsion, interfacial
// force Eqs. 16-19), with std::exp, on disordered states of real scenes. Also
// the inlined exp against std::exp, and each speed lever against the default.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <string>
#include <vector>

#include "core/fast_exp.hpp"
#include "core/scene_io/scene_json.hpp"
#include "core/simulation.hpp"

using namespace dca::core;

namespace {

Scene scene_from(const std::string& file, std::vector<std::string> sets = {}) {
  return load_scene(std::string(DCA_SOURCE_DIR) + "/scenes/" + file, sets);
}

// Brute-force accelerations of the current state, straight from the equations.
std::vector<Vec<2>> reference_accelerations(const Simulation<2>& sim) {
  const Scene& s = sim.scene();
  const auto& p = sim.particles();
  const double h = s.resolution.h(), L0 = s.resolution.L0, c = s.material.sound_speed;
  const double rc = s.kernel.cutoff_over_h * h, sigma = 1.0 / (M_PI * h * h);
  auto gw = [&](double r2) { return -2.0 / (h * h) * sigma * std::exp(-r2 / (h * h)); };
  PairLaw law = NoPairForce{};
  PairStrengths alpha;
  if (s.forces.pair_force) {
    law = s.forces.pair_force->law;
    alpha = s.forces.pair_force->strengths;
    std::visit(
        [&](auto& l) {
          if constexpr (!std::is_same_v<std::decay_t<decltype(l)>, NoPairForce>) l.prepare(h, L0);
        },
        law);
  }
  const double rf = std::visit([](const auto& l) { return l.range(); }, law);
  std::optional<MonaghanKajtarWall> wall = s.forces.wall_repulsion;
  if (wall) wall->prepare(c, L0);
  std::optional<InterfacialViscosity> iv = s.forces.interfacial_viscosity;
  if (iv) iv->prepare(L0);
  const bool mirror = s.forces.wall_pressure == WallPressure::mirror;
  Vec<2> g = Vec<2>::Zero();
  if (s.forces.gravity) g = {s.forces.gravity->gx, s.forces.gravity->gy};
  std::vector<Vec<2>> out(p.size(), Vec<2>::Zero());
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.phase[i] != Phase::liquid) continue;
    Vec<2> a = g, swdv = Vec<2>::Zero();
    double sw = 0, rmin2 = INFINITY;
    const double pri = p.p[i] / (p.rho[i] * p.rho[i]);
    for (std::size_t j = 0; j < p.size(); ++j) {
      const Vec<2> dx = p.x[i] - p.x[j], dv = p.v[i] - p.v[j];
      const double r2 = dx.squaredNorm();
      if (r2 == 0.0) continue;
      const bool solid = p.phase[j] == Phase::solid;
      if (r2 < rc * rc) {
        double sp = s.forces.pressure ? pri + p.p[j] / (p.rho[j] * p.rho[j]) : 0.0;
        if (s.forces.pressure && mirror && solid)
          sp = 2.0 * std::max(p.p[i], 0.0) / (p.rho[i] * p.rho[i]);
        if (const auto& av = s.forces.artificial_viscosity;
            av && (av->solid_pairs != 0 || !solid)) {
          const double vx = dv.dot(dx);
          if (vx < 0) {
            const double mu = h * vx / (r2 + 0.01 * h * h);
            sp += (-av->alpha * c * mu + av->beta * mu * mu) / (0.5 * (p.rho[i] + p.rho[j]));
          }
        }
        if (const auto& lv = s.forces.laminar_viscosity; lv && (lv->solid_pairs != 0 || !solid))
          a += p.m[j] * 2.0 * s.material.eta / (p.rho[i] * p.rho[j]) * gw(r2) * r2 /
               (r2 + 0.01 * h * h) * dv;
        a -= p.m[j] * sp * gw(r2) * dx;
      }
      if (r2 < rf * rf) {
        const double r = std::sqrt(r2);
        const double f = std::visit([&](const auto& l) { return l.f(r); }, law);
        a += alpha.of(Phase::liquid, p.phase[j]) * f / (p.m[i] * r) * dx;
      }
      if (wall && solid && r2 < wall->range() * wall->range())
        a += wall->coefficient(r2, p.m[i], p.m[j]) * dx;
      if (iv && iv->eta_star > 0 && solid && r2 <= iv->r2_max) {
        const Vec<2> dvt = dv - (dv.dot(dx) / r2) * dx;
        if (iv->weight == InterfacialWeight::hard) {
          a -= iv->coef / p.m[i] * dvt;
        } else {
          const double w = iv->pair_weight(std::sqrt(r2));
          sw += w, swdv += w * dvt, rmin2 = std::min(rmin2, r2);
        }
      }
    }
    if (sw > 0) a -= iv->coef / p.m[i] * iv->layer_factor(std::sqrt(rmin2)) / sw * swdv;
    out[i] = a;
  }
  return out;
}

// Largest |a - a_ref| over the liquid, relative to the largest |a_ref|.
double relative_error(const Simulation<2>& sim) {
  const auto ref = reference_accelerations(sim);
  double err = 0, scale = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    err = std::max(err, (sim.particles().a[i] - ref[i]).norm());
    scale = std::max(scale, ref[i].norm());
  }
  return err / scale;
}

void check_scene(Scene s, int steps) {
  s.threads = 2;
  for (auto precision : {Precision::double_, Precision::float_}) {
    for (double k : {1.0, 2.0}) {
      Scene t = s;
      t.numerics.pair_precision = precision;
      t.numerics.cells_per_radius = k;
      Simulation<2> sim(t);
      for (int n = 0; n < steps; ++n) REQUIRE(sim.step());
      // After a step the velocities are a half kick past those the forces saw.
      sim.refresh();
      const double err = relative_error(sim);
      CAPTURE(s.name, precision == Precision::float_ ? "float" : "double", k, err);
      // double: round-off of ~250-term sums with cancellation; float: its
      // 6e-8 epsilon times the same cancellation.
      CHECK(err < (precision == Precision::float_ ? 1e-4 : 1e-11));
    }
  }
}

}  // namespace

TEST_CASE("FastExp: within 1 ulp of std::exp on the pair loops' range", "[pair_loops]") {
  double worst_d = 0, worst_f = 0;
  for (int k = 0; k <= 200000; ++k) {
    const double x = -80.0 * k / 200000;
    worst_d = std::max(worst_d, std::abs(fast_exp(x) - std::exp(x)) / std::exp(x));
    const float xf = static_cast<float>(x);
    const double ef = std::exp(static_cast<double>(xf));
    worst_f = std::max(worst_f, std::abs(fast_exp(xf) - ef) / ef);
  }
  CAPTURE(worst_d / DBL_EPSILON, worst_f / FLT_EPSILON);
  CHECK(worst_d <= 1.5 * DBL_EPSILON);
  CHECK(worst_f <= 1.5 * FLT_EPSILON);
  // Far below the range: finite and tiny, so a masked-out lane never makes a NaN.
  CHECK(fast_exp(-1e300) >= 0.0);
  CHECK(fast_exp(-1e300) < 1e-300);
  CHECK(fast_exp(-1e30f) < 1e-37f);
  CHECK(fast_exp(0.0) == 1.0);
}

TEST_CASE("PairLoops: free droplet (pair force, Monaghan) equals brute force", "[pair_loops]") {
  Scene s = scene_from("free_droplet.json");
  s.blocks.at(0).cells = {20, 20, 1};
  check_scene(s, 30);
}

TEST_CASE(
    "PairLoops: capillary tube (walls, gravity, first-layer interfacial force) equals "
    "brute force",
    "[pair_loops]") {
  Scene s = scene_from("capillary_tube.json", {"eta_star=0.003", "substrate.speed=0.1",
                                               "substrate.settle=0", "substrate.ramp=0"});
  check_scene(s, 10);
}

TEST_CASE(
    "PairLoops: slip channel (Morris viscosity, hard interfacial force, mirror pressure) "
    "equals brute force",
    "[pair_loops]") {
  Scene s = scene_from("slip_couette_coarse.json",
                       {"forces.interfacial_viscosity.weight=hard", "forces.pressure.wall=mirror"});
  check_scene(s, 10);
}
