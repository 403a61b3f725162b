// The vectorised pair loops (core/pair_loops_impl.hpp) against a plain scalar
// brute-force sum over all pairs written from the equations of every force in
// core/forces/force_models.hpp (pressure Eq. 9, artificial viscosity Eqs. 10-12,
// laminar viscosity, pair force, wall repulsion, gravity, interfacial force
// Eqs. 16-19), with std::exp, on disordered states of real scenes; the scenes
// together turn on every force of the list. Also the inlined exp against
// std::exp, and each speed lever against the default.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "core/fast_exp.hpp"
#include "core/scene_io/scene_json.hpp"
#include "core/simulation.hpp"

using namespace dca::core;

namespace {

Scene scene_from(const std::string& file, std::vector<std::string> sets = {}) {
  return load_scene(std::string(DCA_SOURCE_DIR) + "/scenes/" + file, sets);
}

// What each force's brute-force sum reads: the run's (mass-scaled) scene and
// particles, the kernel with std::exp, and the models' prepared values.
struct RefContext {
  const Scene& s;
  const Particles<2>& p;
  ForceContext ctx;
  double h, rc, sigma;
  const WallFrames<2>* frames;  // the run's wall normals and depths (navier wall)
  double e_c = 0;               // smooth cut-off: exp(-rc^2/h^2), else 0 (docs/model.md, Eq. 7)
  double gw(double r2) const { return -2.0 / (h * h) * sigma * (std::exp(-r2 / (h * h)) - e_c); }
};

// The 2D Gaussian's sigma and e_c for the scene's cut-off, from docs/model.md.
std::pair<double, double> reference_sigma(const Scene& s) {
  const double h = s.resolution.h(), sc = s.kernel.cutoff_over_h * s.kernel.cutoff_over_h;
  if (s.kernel.cutoff == KernelCutoff::truncated) return {1.0 / (M_PI * h * h), 0.0};
  const double e = std::exp(-sc);
  return {1.0 / (M_PI * h * h * (1.0 - e * (1.0 + sc + 0.5 * sc * sc))), e};
}

// One pair (i, j), r > 0.
struct RefPair {
  std::size_t i, j;
  Vec<2> dx, dv;
  double r2;
  bool solid;  // j is a solid particle
};

// The brute-force sum of one force model, written from its equations: every
// model of ForceModels needs one (a new force fails to compile here until it
// has one). begin(i) starts particle i, pair() adds (i, j), finish() ends i.
template <class M>
struct Reference {
  static_assert(sizeof(M) == 0,
                "add the brute-force sum of this force (tests/test_pair_loops.cpp)");
};

template <>
struct Reference<Pressure> {  // Eq. 9, solids symmetric or mirrored
  std::optional<Pressure> m;
  void begin(const RefContext&, std::size_t, Vec<2>&) {}
  void pair(const RefContext& c, const RefPair& q, Vec<2>& a) {
    if (!m || q.r2 >= c.rc * c.rc) return;
    const auto& p = c.p;
    double sp = p.p[q.i] / (p.rho[q.i] * p.rho[q.i]) + p.p[q.j] / (p.rho[q.j] * p.rho[q.j]);
    if (m->wall == WallPressure::mirror && q.solid)
      sp = 2.0 * std::max(p.p[q.i], 0.0) / (p.rho[q.i] * p.rho[q.i]);
    a -= p.m[q.j] * sp * c.gw(q.r2) * q.dx;
  }
  void finish(const RefContext&, std::size_t, Vec<2>&) {}
};

template <>
struct Reference<ArtificialViscosity> {  // Eqs. 10-12
  std::optional<ArtificialViscosity> m;
  void begin(const RefContext&, std::size_t, Vec<2>&) {}
  void pair(const RefContext& c, const RefPair& q, Vec<2>& a) {
    if (!m || q.r2 >= c.rc * c.rc || (q.solid && m->solid_pairs == 0)) return;
    const double vx = q.dv.dot(q.dx), h = c.h;
    if (vx >= 0) return;
    const double mu = h * vx / (q.r2 + 0.01 * h * h);
    const double pi =
        (-m->alpha * c.ctx.c * mu + m->beta * mu * mu) / (0.5 * (c.p.rho[q.i] + c.p.rho[q.j]));
    a -= c.p.m[q.j] * pi * c.gw(q.r2) * q.dx;
  }
  void finish(const RefContext&, std::size_t, Vec<2>&) {}
};

template <>
struct Reference<LaminarViscosity> {  // Morris et al. (1997), Eq. 8 (and Sec. 3.3: navier)
  std::optional<LaminarViscosity> m;
  void begin(const RefContext&, std::size_t, Vec<2>&) {}
  void pair(const RefContext& c, const RefPair& q, Vec<2>& a) {
    if (!m || q.r2 >= c.rc * c.rc || (q.solid && m->solid_pairs == 0)) return;
    const auto& p = c.p;
    const double h = c.h;
    // navier: the wall particle carries v_j - U = (v_i - U)(Ls - d_j)/(Ls + d_i).
    double f = 1.0;
    if (q.solid && m->wall == ViscousWall::navier) {
      const Vec<2> n = c.frames->normal[p.id[q.j]];
      const double dj = c.frames->depth[p.id[q.j]];
      const double di = std::max(q.dx.dot(n) - dj, m->min_distance_over_L0 * c.s.resolution.L0);
      if (n.squaredNorm() > 0) f = (di + dj) / (m->slip_length + di);
    }
    a += f * p.m[q.j] * 2.0 * c.s.material.eta / (p.rho[q.i] * p.rho[q.j]) * c.gw(q.r2) * q.r2 /
         (q.r2 + 0.01 * h * h) * q.dv;
  }
  void finish(const RefContext&, std::size_t, Vec<2>&) {}
};

template <>
struct Reference<PairForce> {  // alpha_ij F(r) / (m_i r) x_ij
  std::optional<PairForce::Prepared> m;
  void begin(const RefContext&, std::size_t, Vec<2>&) {}
  void pair(const RefContext& c, const RefPair& q, Vec<2>& a) {
    if (!m) return;
    const double rf = std::visit([](const auto& l) { return l.range(); }, m->law);
    if (q.r2 >= rf * rf) return;
    const double r = std::sqrt(q.r2);
    const double f = std::visit([&](const auto& l) { return l.f(r); }, m->law);
    a += m->strengths.of(Phase::liquid, c.p.phase[q.j]) * f / (c.p.m[q.i] * r) * q.dx;
  }
  void finish(const RefContext&, std::size_t, Vec<2>&) {}
};

template <>
struct Reference<WallRepulsion> {  // Monaghan & Kajtar (2009), Eq. 3.1
  std::optional<WallRepulsion::Prepared> m;
  void begin(const RefContext&, std::size_t, Vec<2>&) {}
  void pair(const RefContext& c, const RefPair& q, Vec<2>& a) {
    if (!m || !q.solid || q.r2 >= m->range() * m->range()) return;
    const double r = std::sqrt(q.r2), qw = r / m->hw;
    const double w = (1 + 2.5 * qw + 2 * qw * qw) * std::pow(2 - qw, 5) / 32;
    a += m->k_over_beta * w / q.r2 * 2 * c.p.m[q.j] / (c.p.m[q.i] + c.p.m[q.j]) * q.dx;
  }
  void finish(const RefContext&, std::size_t, Vec<2>&) {}
};

template <>
struct Reference<Gravity> {  // Eq. 20
  std::optional<Gravity> m;
  void begin(const RefContext&, std::size_t, Vec<2>& a) {
    if (m) a += Vec<2>(m->gx, m->gy);
  }
  void pair(const RefContext&, const RefPair&, Vec<2>&) {}
  void finish(const RefContext&, std::size_t, Vec<2>&) {}
};

template <>
struct Reference<ContactLineFriction> {  // not a pair force: applied after the loop
  std::optional<ContactLineFriction> m;
  void begin(const RefContext&, std::size_t, Vec<2>&) {}
  void pair(const RefContext&, const RefPair&, Vec<2>&) {}
  void finish(const RefContext&, std::size_t, Vec<2>&) {}
};

template <>
struct Reference<ContactLinePinning> {  // not a pair force: applied after the loop
  std::optional<ContactLinePinning> m;
  void begin(const RefContext&, std::size_t, Vec<2>&) {}
  void pair(const RefContext&, const RefPair&, Vec<2>&) {}
  void finish(const RefContext&, std::size_t, Vec<2>&) {}
};

template <>
struct Reference<InterfacialViscosity> {  // Eqs. 16-19
  std::optional<InterfacialViscosity::Prepared> m;
  bool scope = false;
  Vec<2> swdv = Vec<2>::Zero();
  double sw = 0, rmin2 = INFINITY;
  void begin(const RefContext& c, std::size_t i, Vec<2>&) {
    sw = 0, swdv = Vec<2>::Zero(), rmin2 = INFINITY;
    scope = m && c.p.rho[i] < m->rho_max;
  }
  void pair(const RefContext& c, const RefPair& q, Vec<2>& a) {
    if (!scope || !q.solid || q.r2 > m->r2_max) return;
    const Vec<2> dvt = q.dv - (q.dv.dot(q.dx) / q.r2) * q.dx;
    if (m->weight == InterfacialWeight::hard) {
      a -= m->coef / c.p.m[q.i] * dvt;
    } else {
      const double w = m->pair_weight(std::sqrt(q.r2));
      sw += w, swdv += w * dvt, rmin2 = std::min(rmin2, q.r2);
    }
  }
  void finish(const RefContext& c, std::size_t i, Vec<2>& a) {
    if (sw > 0) a -= m->coef / c.p.m[i] * m->layer_factor(std::sqrt(rmin2)) / sw * swdv;
  }
};

template <class M>
Reference<M> make_reference(const RefContext& c, const std::optional<M>& spec) {
  if constexpr (std::is_same_v<decltype(Reference<M>{}.m), std::optional<M>>) {
    return {spec};
  } else {
    Reference<M> r;
    if (spec && model_active(*spec)) r.m = spec->prepare(c.ctx);
    return r;
  }
}

// Brute-force accelerations of the current state, straight from the equations
// of every force in the list.
std::vector<Vec<2>> reference_accelerations(const Simulation<2>& sim) {
  const Scene& s = sim.scene();
  const auto& p = sim.particles();
  const double h = s.resolution.h();
  const auto [sigma, e_c] = reference_sigma(s);
  RefContext c{s, p, {}, h, s.kernel.cutoff_over_h * h, sigma, &sim.wall_frames(), e_c};
  c.ctx.dim = 2;
  c.ctx.h = h;
  c.ctx.L0 = s.resolution.L0;
  c.ctx.support = c.rc;
  c.ctx.c = s.material.sound_speed;
  c.ctx.rho0 = s.material.rho0;
  c.ctx.eta = s.material.eta;
  c.ctx.m0 = s.material.rho0 * s.resolution.L0 * s.resolution.L0;
  for (const auto& b : s.blocks) c.ctx.solids |= b.phase == Phase::solid;
  auto refs = [&]<class... E>(ModelList<E...>*) {
    return std::tuple{make_reference(c, s.forces.*E::field)...};
  }(static_cast<ForceModels*>(nullptr));
  std::vector<Vec<2>> out(p.size(), Vec<2>::Zero());
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.phase[i] != Phase::liquid) continue;
    Vec<2> a = Vec<2>::Zero();
    std::apply([&](auto&... r) { (r.begin(c, i, a), ...); }, refs);
    for (std::size_t j = 0; j < p.size(); ++j) {
      Vec<2> dx = p.x[i] - p.x[j];
      if (s.periodic_x) {  // the nearest image along a periodic x
        const double period = (*s.periodic_x)[1] - (*s.periodic_x)[0];
        dx[0] -= period * std::round(dx[0] / period);
      }
      const RefPair q{i, j, dx, p.v[i] - p.v[j], dx.squaredNorm(), p.phase[j] == Phase::solid};
      if (q.r2 == 0.0) continue;
      std::apply([&](auto&... r) { (r.pair(c, q, a), ...); }, refs);
    }
    std::apply([&](auto&... r) { (r.finish(c, i, a), ...); }, refs);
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

TEST_CASE(
    "PairLoops: periodic channel (navier wall, pair force, wall repulsion) equals brute force",
    "[pair_loops]") {
  // Coarse and short along x, so that many pairs meet through the period.
  Scene s = scene_from("slip_couette_periodic_tube_forces.json",
                       {"resolution.L0=5e-5", "slip_length=5e-5", "geometry.jitter=0.2"});
  s.periodic_x = std::array<double, 2>{0.0, 0.0015};
  for (auto& b : s.blocks) b.cells[0] = 30, b.size.reset();
  check_scene(s, 10);
}

TEST_CASE("PairLoops: the smooth kernel cut-off (tube, every wall force) equals brute force",
          "[pair_loops]") {
  Scene s = scene_from("capillary_tube.json",
                       {"eta_star=0.003", "substrate.speed=0.1", "substrate.settle=0",
                        "substrate.ramp=0", "kernel.cutoff=\"smooth\""});
  check_scene(s, 10);
  // The summation density, brute force from the smooth shape at the start.
  Simulation<2> sim(s);
  const auto& p = sim.particles();
  const auto [sigma, e_c] = reference_sigma(s);
  const double h = s.resolution.h(), rc = s.kernel.cutoff_over_h * h, sc = rc * rc / (h * h);
  double worst = 0;
  for (std::size_t i = 0; i < p.size(); i += 7) {
    double rho = 0;
    for (std::size_t j = 0; j < p.size(); ++j) {
      const double q2 = (p.x[i] - p.x[j]).squaredNorm() / (h * h);
      if (q2 < sc) rho += p.m[j] * sigma * (std::exp(-q2) - e_c * (1.0 + sc - q2));
    }
    worst = std::max(worst, std::abs(p.rho[i] - rho) / rho);
  }
  CAPTURE(worst);
  CHECK(worst < 1e-12);  // round-off of ~250-term sums
}

TEST_CASE("PairLoops: the brute-force scenes turn on every force of the list", "[pair_loops]") {
  const std::vector<Scene> scenes = {
      scene_from("free_droplet.json"), scene_from("capillary_tube.json", {"eta_star=0.003"}),
      scene_from("slip_couette_coarse.json",
                 {"forces.interfacial_viscosity.weight=hard", "forces.pressure.wall=mirror"})};
  std::set<std::string> on, all;
  ForceModels::for_each([&]<class E>() {
    if constexpr (requires { E::Model::kAfterPairLoop; }) return;  // nothing in the pair loop
    all.insert(std::string(E::Model::kKey));
    for (const auto& s : scenes)
      if (s.forces.*E::field) on.insert(std::string(E::Model::kKey));
  });
  CHECK(on == all);
}
