#include "core/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <string>

#include "core/errors.hpp"

namespace dca::core {

namespace {

// The scene the engine runs under /numerics/mass_scaling (scene.hpp says why
// each quantity scales as it does).
Scene mass_scaled(const Scene& in) {
  const double k = in.numerics.mass_scaling;
  if (k == 1.0) return in;
  Scene s = in;
  s.material.rho0 *= k;
  s.material.sound_speed /= std::sqrt(k);
  if (s.forces.gravity) {
    s.forces.gravity->gx /= k;
    s.forces.gravity->gy /= k;
    s.forces.gravity->gz /= k;
  }
  if (s.forces.artificial_viscosity) s.forces.artificial_viscosity->alpha /= std::sqrt(k);
  return s;
}

}  // namespace

template <int Dim>
Simulation<Dim>::Simulation(const Scene& input) : scene_(mass_scaled(input)) {
  const Scene& scene = scene_;
  if (scene.dimension != Dim) throw SceneError("/dimension", "engine built for another dimension");
  h_ = scene.resolution.h();
  kernel_ = GaussianKernel<Dim>{h_, scene.kernel.cutoff_over_h,
                                scene.kernel.cutoff == KernelCutoff::smooth};
  eos_ = TaitEos{scene.material.rho0, scene.material.sound_speed, scene.material.chi,
                 scene.material.p_floor};
  if (const auto [first, second] = exclusive_clash(scene.forces); !first.empty())
    throw SceneError("/forces",
                     "one bulk viscosity: " + std::string(first) + " or " + std::string(second));
  // A line's centroid is an average of positions: it has no meaning across a period.
  if (scene.forces.contact_line_friction && scene.periodic_x)
    throw SceneError("/forces/contact_line_friction",
                     "not with geometry.periodic_x (contact lines are followed by their "
                     "centroids, which a periodic x would split)");
  setup_.h = h_;
  setup_.support = kernel_.support();
  setup_.sigma = kernel_.sigma();
  setup_.shift0 = kernel_.shift0(), setup_.shift1 = kernel_.shift1();
  setup_.threads = threads();
  prepare_forces();
  build_particles();
  p_.shrink_to_fit();
  if (scene.periodic_x) set_periodic_x(*scene.periodic_x);
  if (scene.density == DensityMethod::continuity)
    for (auto& r : p_.rho) r = scene.material.rho0;  // the lattice is at rest at rho0

  // The domain: the initial bounding box grown by domain_margin extents on each
  // side. A particle outside it has escaped (a blow-up, or a free flight).
  domain_lo_ = p_.x[0];
  domain_hi_ = p_.x[0];
  for (const auto& x : p_.x)
    domain_lo_ = domain_lo_.cwiseMin(x), domain_hi_ = domain_hi_.cwiseMax(x);
  const V extent = (domain_hi_ - domain_lo_).cwiseMax(V::Constant(search_radius_));
  domain_lo_ -= scene.domain_margin * extent;
  domain_hi_ += scene.domain_margin * extent;

  if (const double k = scene.numerics.mass_scaling; k != 1.0 && scene.substrate) {
    // Reynolds number of the substrate motion across the liquid, at the scaled density.
    double width = 0;
    for (const auto& b : scene.blocks)
      if (b.phase == Phase::liquid) width = std::max(width, b.cells[0] * scene.resolution.L0);
    const double re =
        scene.material.rho0 * scene.substrate->speed * width / std::max(scene.material.eta, 1e-300);
    if (re > 0.1) {
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "mass_scaling %.3g: Reynolds number of the substrate motion %.3g > 0.1; "
                    "inertia is no longer negligible",
                    k, re);
      warnings_.push_back(buf);
    }
  }
  if (scene.substrate && scene.substrate->speed > scene.stability.max_mach * eos_.c) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "substrate speed %.3g m/s exceeds %.3g c (c = %.3g m/s): weak compressibility "
                  "needs c >= %.3g m/s",
                  scene.substrate->speed, scene.stability.max_mach, eos_.c,
                  scene.substrate->speed / scene.stability.max_mach);
    warnings_.push_back(buf);
  }
  refresh();
  measure_extremes();
  const auto lim = dt_limits();
  if (scene.time.dt > 0 && scene.time.dt > lim.min() * (1 + 1e-12)) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "fixed dt = %.4g s exceeds the CFL limit %.4g s (sound %.4g, force %.4g, viscous "
                  "%.4g); use dt <= %.4g or 0 for adaptive",
                  scene.time.dt, lim.min(), lim.sound, lim.force, lim.viscous, lim.min());
    throw SceneError("/time/dt", buf);
  }
}

// Each model's runtime state from its spec (force_models.hpp), and the
// neighbour search radius: the longest range of the kernel and the forms.
template <int Dim>
void Simulation<Dim>::prepare_forces() {
  const Scene& scene = scene_;
  ForceContext& ctx = force_context_;
  ctx.dim = Dim;
  ctx.h = h_;
  ctx.L0 = scene.resolution.L0;
  ctx.support = kernel_.support();
  ctx.c = eos_.c;
  ctx.rho0 = scene.material.rho0;
  ctx.eta = scene.material.eta;
  ctx.m0 = scene.material.rho0 * std::pow(scene.resolution.L0, Dim);
  ctx.solids = std::any_of(scene.blocks.begin(), scene.blocks.end(),
                           [](const Block& b) { return b.phase == Phase::solid; });
  forces_ = dca::core::prepare_forces(scene.forces, ctx);
  if (const auto& pf = std::get<std::optional<PairForce::Prepared>>(forces_)) {
    law_ = pf->law;
    alpha_ = pf->strengths;
  }
  search_radius_ = kernel_.support();
  for_each_form(forces_,
                [&](const auto& f) { search_radius_ = std::max(search_radius_, form_range(f)); });
}

// The period must hold 2k+1 cells of radius / k (k = cells_per_radius), so
// that a pair is seen once, through its nearest image.
template <int Dim>
void Simulation<Dim>::set_periodic_x(const std::array<double, 2>& x) {
  const int k = static_cast<int>(scene_.numerics.cells_per_radius);
  const double period = x[1] - x[0];
  const double need = CellList<Dim>::min_periodic_cells(k) * search_radius_ * (1.0 + 1e-9) / k;
  if (period < need) {
    char buf[240];
    std::snprintf(buf, sizeof buf,
                  "period %.6g m is too short for the neighbour search radius %.6g m: allowed "
                  ">= %.6g m (%d / %d radii at numerics.cells_per_radius = %d)",
                  period, search_radius_, need, CellList<Dim>::min_periodic_cells(k), k, k);
    throw SceneError("/geometry/periodic_x", buf);
  }
  cells_.set_periodic_x(x[0], x[1]);
  for (auto& xi : p_.x) xi[0] = cells_.wrap_x(xi[0]);  // jittered particles at an end
}

template <int Dim>
int Simulation<Dim>::threads() const {
  return scene_.threads ? static_cast<int>(scene_.threads) : omp_get_max_threads();
}

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
}  // namespace

// One neighbour sort, then the density and force loops on packed copies.
template <int Dim>
template <class Real>
void Simulation<Dim>::pair_loops(PackedParticles<Dim, Real>& q, bool density) {
  auto t0 = Clock::now();
  cells_.build(p_, search_radius_, static_cast<int>(scene_.numerics.cells_per_radius));
  // float keeps digits by working relative to the grid origin; double uses the
  // engine's own coordinates, so that a lattice pair at exactly the cut-off is
  // in or out the same way as in the probes and the tests' brute-force sums
  // (shifted coordinates round such a tie differently: a 1e-5 density jump).
  q.pack_kinematics(p_, std::is_same_v<Real, float> ? cells_.origin() : V::Zero());
  if (!wall_frames_.depth.empty()) q.pack_wall_frame(p_, wall_frames_);
  times_.neighbours += seconds_since(t0);
  t0 = Clock::now();
  if (density) density_loop(cells_, q, setup_, q.scratch, p_.rho);
  compute_pressure();
  q.pack_pressure(p_);
  times_.density += seconds_since(t0);
  t0 = Clock::now();
  force_loop(cells_, q, setup_, forces_, q.scratch, p_.a);
  times_.forces += seconds_since(t0);
}

// Each contact line's friction and pinning, shared equally by its region's
// particles: the total per unit depth is the laws' force at the line's
// measured speed.
template <int Dim>
void Simulation<Dim>::apply_contact_line_friction() {
  const auto& spec = scene_.forces.contact_line_friction;
  if (!spec) return;
  const double L0 = scene_.resolution.L0;
  const ContactLineRule rule{spec->density_threshold * scene_.material.rho0,
                             spec->wall_distance_over_L0 * L0, spec->speed_window, L0,
                             spec->foot_extent_over_L0 * L0};
  contact_lines_.update(p_, cells_, wall_frames_, rule, t_positions_);
  const auto& pin = scene_.forces.contact_line_pinning;
  if (spec->zeta == 0 && !pin) return;
  for (const auto& l : contact_lines_.lines()) {
    if (!l.has_speed) continue;
    // The split scheme: the members' sliding enters at its present speed, so
    // that the friction's fastest feedback has no lag (core/forces/contact_line_friction.hpp).
    const double v = spec->split > 0 ? l.v - l.u_mean + l.u : l.v;
    const double F = spec->force(v) + (pin ? pin->force(l.v) : 0.0);
    const double f = F / static_cast<double>(l.members.size());
    for (const auto i : l.members) p_.a[i] += (f / p_.m[i]) * l.tangent;
  }
}

template <int Dim>
void Simulation<Dim>::refresh() {
  const bool density = scene_.density == DensityMethod::summation;
  if (scene_.numerics.pair_precision == Precision::float_)
    pair_loops(packed_f_, density);
  else
    pair_loops(packed_d_, density);
  if (scene_.forces.contact_line_friction) {
    const auto t0 = Clock::now();
    apply_contact_line_friction();
    times_.contact_lines += seconds_since(t0);
  }
  // The time-step limits need the speeds and accelerations of this state, also
  // before the first step (the fixed-dt check) and after edits by a caller.
  update_maxima();
}

template <int Dim>
std::size_t Simulation<Dim>::bytes() const {
  std::size_t b = 0;
  const auto& p = p_;
  b += (p.x.capacity() + p.v.capacity() + p.a.capacity()) * sizeof(V);
  b += (p.m.capacity() + p.rho.capacity() + p.p.capacity() + p.p_vir.capacity() +
        p.ksum.capacity() + drho_.capacity()) *
       sizeof(double);
  b += p.phase.capacity() * sizeof(Phase) + p.id.capacity() * sizeof(std::uint32_t);
  b += p.scratch_bytes();
  return b + cells_.bytes() + packed_d_.bytes() + packed_f_.bytes();
}

template <int Dim>
void Simulation<Dim>::update_maxima() {
  double vmax2 = 0, amax2 = 0;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    vmax2 = std::max(vmax2, p_.v[i].squaredNorm());
    amax2 = std::max(amax2, p_.a[i].squaredNorm());
  }
  v_max_ = std::sqrt(vmax2);
  a_max_ = std::sqrt(amax2);
}

// out_i = sum_j weight(j) W_ij over all particles: the one kernel-sum loop behind
// the summation density (weight m_j) and the kernel-sum interface test (m_j / rho_j).
template <int Dim>
template <class Weight>
void Simulation<Dim>::kernel_sum(Weight weight, std::vector<double>& out) {
  const double rc2 = kernel_.support() * kernel_.support();
  const long n = static_cast<long>(p_.size());
#pragma omp parallel for schedule(static) num_threads(threads())
  for (long i = 0; i < n; ++i) {
    const V xi = p_.x[i];
    double sum = 0;
    cells_.for_each_range(xi, [&](std::uint32_t b, std::uint32_t e, const V& xs) {
      for (std::uint32_t j = b; j < e; ++j) {
        const double r2 = (xs - p_.x[j]).squaredNorm();
        if (r2 < rc2) sum += weight(j) * kernel_.w(r2);
      }
    });
    out[i] = sum;
  }
}

template <int Dim>
void Simulation<Dim>::advance_density(double dt) {
  const double rc2 = kernel_.support() * kernel_.support();
  const long n = static_cast<long>(p_.size());
  drho_.resize(p_.size());
#pragma omp parallel for schedule(static) num_threads(threads())
  for (long i = 0; i < n; ++i) {
    const V xi = p_.x[i], vi = p_.v[i];
    double rate = 0;
    cells_.for_each_range(xi, [&](std::uint32_t b, std::uint32_t e, const V& xs) {
      for (std::uint32_t j = b; j < e; ++j) {
        const V dx = xs - p_.x[j];
        const double r2 = dx.squaredNorm();
        if (r2 < rc2 && r2 > 0.0)
          rate += p_.m[j] * kernel_.dwdr_over_r(r2) * (vi - p_.v[j]).dot(dx);
      }
    });
    drho_[i] = rate;
  }
  for (long i = 0; i < n; ++i) p_.rho[i] += dt * drho_[i];
}

// Solid particles read their pressure from their own summation density (liquid
// and solid neighbours), floored at zero: a wall never pulls liquid through its
// pressure. docs/model.md saw negative pressure in the wall suck liquid through it.
template <int Dim>
void Simulation<Dim>::compute_pressure() {
  for (std::size_t i = 0; i < p_.size(); ++i) {
    const double pr = eos_.pressure(p_.rho[i]);
    p_.p[i] = (p_.phase[i] == Phase::solid && pr < 0.0) ? 0.0 : pr;
  }
}

template <int Dim>
double Simulation<Dim>::sound_dt(double v) const {
  return scene_.time.cfl_sound * h_ / (eos_.c + v);
}

template <int Dim>
TimeStepLimits Simulation<Dim>::dt_limits() const {
  const auto& ts = scene_.time;
  TimeStepLimits lim;
  lim.sound = sound_dt(v_max_);
  lim.force = a_max_ > 0 ? ts.cfl_force * std::sqrt(h_ / a_max_) : kInf;
  lim.viscous = kInf;
  for_each_form(forces_, [&](const auto& f) {
    lim.viscous = std::min(lim.viscous, form_viscous_dt(f, force_context_, ts.cfl_viscous));
  });
  return lim;
}

template <int Dim>
bool Simulation<Dim>::step() {
  start_solid_motion();
  if (scene_.time.dt > 0) {
    dt_ = scene_.time.dt;
  } else {
    const TimeStepLimits lim = dt_limits();
    dt_ = lim.min();
    ++dt_bound_[dt_ == lim.sound ? 0 : (dt_ == lim.force ? 1 : 2)];
  }
  auto t0 = Clock::now();
  const double half = 0.5 * dt_;
  const long n = static_cast<long>(p_.size());
  for (auto& reg : solids_) reg.offset += dt_ * reg.factor * reg.v;
  for (long i = 0; i < n; ++i) {
    if (p_.phase[i] == Phase::liquid) p_.v[i] += half * p_.a[i];
    p_.x[i] += dt_ * p_.v[i];  // solids move with their prescribed velocity
  }
  if (cells_.periodic())
    for (long i = 0; i < n; ++i) p_.x[i][0] = cells_.wrap_x(p_.x[i][0]);
  t_positions_ = t_ + dt_;
  // Positions must be finite and inside before the grid is built on them.
  const bool inside = check_state(fail_reason_, fail_detail_);
  times_.integration += seconds_since(t0);
  if (!inside) return false;
  if (scene_.density == DensityMethod::continuity) {
    t0 = Clock::now();
    cells_.build(p_, search_radius_, static_cast<int>(scene_.numerics.cells_per_radius));
    advance_density(dt_);  // x^{n+1} with v^{n+1/2}
    times_.density += seconds_since(t0);
  }
  refresh();
  t0 = Clock::now();
  for (long i = 0; i < n; ++i)
    if (p_.phase[i] == Phase::liquid) p_.v[i] += half * p_.a[i];
  // Gentle start: a lattice released at once rings (V_max/c ~ 1, 20 % compression);
  // damping the liquid's velocities lets it find its shape quasi-statically first.
  if (t_ < scene_.time.relax) {
    const double keep = std::exp(-dt_ / scene_.time.relax_tau);
    for (long i = 0; i < n; ++i)
      if (p_.phase[i] == Phase::liquid) p_.v[i] *= keep;
  }
  t_ += dt_;
  ++steps_;
  const bool ok =
      check_state(fail_reason_, fail_detail_) && check_guards(fail_reason_, fail_detail_);
  times_.integration += seconds_since(t0);
  return ok;
}

template <int Dim>
void Simulation<Dim>::compute_kernel_sum() {
  kernel_sum([&](std::uint32_t j) { return p_.m[j] / p_.rho[j]; }, p_.ksum);
}

template class Simulation<2>;

}  // namespace dca::core
