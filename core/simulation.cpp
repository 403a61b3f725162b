#include "core/simulation.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <deque>

#include "core/errors.hpp"
#include "core/forces/pressure_gradient.hpp"

namespace dca::core {

template <int Dim>
Simulation<Dim>::Simulation(const Scene& scene) : scene_(scene) {
  if (scene.dimension != Dim) throw SceneError("/dimension", "engine built for another dimension");
  h_ = scene.resolution.h();
  kernel_ = GaussianKernel<Dim>{h_, scene.kernel.cutoff_over_h};
  eos_ = TaitEos{scene.material.rho0, scene.material.sound_speed, scene.material.chi,
                 scene.material.p_floor};
  if (scene.forces.artificial_viscosity && scene.forces.laminar_viscosity)
    throw SceneError("/forces", "one bulk viscosity: artificial_viscosity or laminar_viscosity");
  if (scene.forces.artificial_viscosity) visc_ = *scene.forces.artificial_viscosity;
  if (scene.forces.laminar_viscosity) {
    MorrisViscosity mv = *scene.forces.laminar_viscosity;
    mv.prepare(scene.material.eta);
    visc_ = mv;
  }
  // eta* = 0 is the force switched off: not compiled into the loop at all.
  if (scene.forces.interfacial_viscosity && scene.forces.interfacial_viscosity->eta_star > 0) {
    InterfacialViscosity iv = *scene.forces.interfacial_viscosity;
    iv.prepare(scene.resolution.L0);
    interfacial_ = iv;
  }
  if (scene.forces.wall_repulsion) {
    MonaghanKajtarWall w = *scene.forces.wall_repulsion;
    w.prepare(scene.material.sound_speed, scene.resolution.L0);
    wall_ = w;
  }
  if (scene.forces.pair_force) {
    law_ = scene.forces.pair_force->law;
    alpha_ = scene.forces.pair_force->strengths;
    std::visit(
        [&](auto& l) {
          if constexpr (!std::is_same_v<std::decay_t<decltype(l)>, NoPairForce>) {
            l.dim = Dim;
            l.prepare(h_, scene.resolution.L0);
          }
        },
        law_);
  }
  if (scene.forces.gravity) {
    const auto& g = *scene.forces.gravity;
    const double gv[3] = {g.gx, g.gy, g.gz};
    for (int d = 0; d < Dim; ++d) gravity_[d] = gv[d];
  }
  search_radius_ =
      std::max(kernel_.support(), std::visit([](const auto& l) { return l.range(); }, law_));
  if (const auto* iv = std::get_if<InterfacialViscosity>(&interfacial_))
    search_radius_ = std::max(search_radius_, iv->range());
  build_particles();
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

  refresh();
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

template <int Dim>
void Simulation<Dim>::refresh() {
  cells_.build(p_, search_radius_);
  if (scene_.density == DensityMethod::summation) compute_density();
  compute_pressure();
  compute_accelerations();
  // The time-step limits need the speeds and accelerations of this state, also
  // before the first step (the fixed-dt check) and after edits by a caller.
  update_maxima();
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
#pragma omp parallel for schedule(static) \
    num_threads(scene_.threads ? scene_.threads : omp_get_max_threads())
  for (long i = 0; i < n; ++i) {
    const V xi = p_.x[i];
    double sum = 0;
    cells_.for_each_range(xi, [&](std::uint32_t b, std::uint32_t e) {
      for (std::uint32_t j = b; j < e; ++j) {
        const double r2 = (xi - p_.x[j]).squaredNorm();
        if (r2 < rc2) sum += weight(j) * kernel_.w(r2);
      }
    });
    out[i] = sum;
  }
}

template <int Dim>
void Simulation<Dim>::compute_density() {
  kernel_sum([&](std::uint32_t j) { return p_.m[j]; }, p_.rho);
}

template <int Dim>
void Simulation<Dim>::advance_density(double dt) {
  const double rc2 = kernel_.support() * kernel_.support();
  const long n = static_cast<long>(p_.size());
  drho_.resize(p_.size());
#pragma omp parallel for schedule(static) \
    num_threads(scene_.threads ? scene_.threads : omp_get_max_threads())
  for (long i = 0; i < n; ++i) {
    const V xi = p_.x[i], vi = p_.v[i];
    double rate = 0;
    cells_.for_each_range(xi, [&](std::uint32_t b, std::uint32_t e) {
      for (std::uint32_t j = b; j < e; ++j) {
        const V dx = xi - p_.x[j];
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
// pressure. MODEL.md saw negative pressure in the wall suck liquid through it.
template <int Dim>
void Simulation<Dim>::compute_pressure() {
  for (std::size_t i = 0; i < p_.size(); ++i) {
    const double pr = eos_.pressure(p_.rho[i]);
    p_.p[i] = (p_.phase[i] == Phase::solid && pr < 0.0) ? 0.0 : pr;
  }
}

template <int Dim>
template <int PressureMode, class Law, class Viscosity, class WallForce, class Iv>
void Simulation<Dim>::accelerations_loop(const Law& law, const Viscosity& visc,
                                         const WallForce& wall, const Iv& iv) {
  constexpr bool kMorris = std::is_same_v<Viscosity, MorrisViscosity>;
  const double rk2 = kernel_.support() * kernel_.support();
  double rf2 = 0, rw2 = 0, ri2 = 0;
  bool visc_solids = true, iv_hard = true;
  if constexpr (Law::enabled) rf2 = law.range() * law.range();
  if constexpr (WallForce::enabled) rw2 = wall.range() * wall.range();
  if constexpr (Viscosity::enabled) visc_solids = visc.acts_on_solids();
  double iv_rho_max = kInf;  // contact-line scope: only liquid below this density
  if constexpr (Iv::enabled) {
    ri2 = iv.r2_max, iv_hard = iv.weight == InterfacialWeight::hard;
    if (iv.contact_line_density > 0) iv_rho_max = iv.contact_line_density * scene_.material.rho0;
  }
  const double c = eos_.c, h = h_;
  const long n = static_cast<long>(p_.size());
#pragma omp parallel for schedule(dynamic, 256) \
    num_threads(scene_.threads ? scene_.threads : omp_get_max_threads())
  for (long i = 0; i < n; ++i) {
    if (p_.phase[i] != Phase::liquid) {
      p_.a[i] = V::Zero();
      continue;
    }
    const V xi = p_.x[i], vi = p_.v[i];
    const double rhoi = p_.rho[i], pri = p_.p[i] / (rhoi * rhoi), inv_mi = 1.0 / p_.m[i];
    // Against a solid the liquid sees its own pressure mirrored, floored at zero:
    // the wall pushes back but never pulls liquid in through a negative pressure
    // (MODEL.md: mirroring the full negative pressure sucked liquid through).
    const double pri_wall = 2.0 * std::max(p_.p[i], 0.0) / (rhoi * rhoi);
    const Phase phi = p_.phase[i];
    V acc = gravity_;
    // first_layer interfacial weight: nearest solid, weighted tangential slip.
    double iv_rmin2 = kInf, iv_sw = 0;
    V iv_swdv = V::Zero();
    const double iv_r2 = rhoi < iv_rho_max ? ri2 : -1.0;  // -1: not interfacial
    cells_.for_each_range(xi, [&](std::uint32_t b, std::uint32_t e) {
      for (std::uint32_t j = b; j < e; ++j) {
        const V dx = xi - p_.x[j];
        const double r2 = dx.squaredNorm();
        if (r2 == 0.0) continue;  // self
        if (r2 < rk2) {
          const double gw = kernel_.dwdr_over_r(r2);
          double s = 0;
          if constexpr (PressureMode == kPressureLiquid) {
            s = PressureGradient::coefficient(pri, p_.p[j], p_.rho[j]);
          } else if constexpr (PressureMode == kPressureWithSolids) {
            s = p_.phase[j] == Phase::solid
                    ? pri_wall
                    : PressureGradient::coefficient(pri, p_.p[j], p_.rho[j]);
          }
          if constexpr (Viscosity::enabled) {
            if (visc_solids || p_.phase[j] != Phase::solid) {
              if constexpr (kMorris)
                acc += visc.coefficient(r2, h, gw, p_.m[j], rhoi, p_.rho[j]) * (vi - p_.v[j]);
              else
                s += visc.pi((vi - p_.v[j]).dot(dx), r2, h, c, 0.5 * (rhoi + p_.rho[j]));
            }
          }
          acc -= (p_.m[j] * s * gw) * dx;
        }
        if constexpr (Law::enabled) {
          if (r2 < rf2) {
            const double r = std::sqrt(r2);
            acc += (alpha_.of(phi, p_.phase[j]) * law.f(r) * inv_mi / r) * dx;
          }
        }
        if constexpr (WallForce::enabled) {
          if (r2 < rw2 && p_.phase[j] == Phase::solid)
            acc += wall.coefficient(r2, p_.m[i], p_.m[j]) * dx;
        }
        if constexpr (Iv::enabled) {
          if (r2 <= iv_r2 && p_.phase[j] == Phase::solid) {
            const V dv = vi - p_.v[j];
            const V dvt = dv - (dv.dot(dx) / r2) * dx;  // tangential part (Eq. 17)
            if (iv_hard) {
              acc -= (iv.coef * inv_mi) * dvt;
            } else {
              const double w = iv.pair_weight(std::sqrt(r2));
              iv_sw += w;
              iv_swdv += w * dvt;
              iv_rmin2 = std::min(iv_rmin2, r2);
            }
          }
        }
      }
    });
    if constexpr (Iv::enabled) {
      if (!iv_hard && iv_sw > 0)
        acc -= (iv.coef * inv_mi * iv.layer_factor(std::sqrt(iv_rmin2)) / iv_sw) * iv_swdv;
    }
    p_.a[i] = acc;
  }
}

template <int Dim>
void Simulation<Dim>::compute_accelerations() {
  std::visit(
      [&](const auto& law, const auto& visc, const auto& wall, const auto& iv) {
        if (!scene_.forces.pressure)
          accelerations_loop<kPressureOff>(law, visc, wall, iv);
        else if (solids_.empty() || scene_.forces.wall_pressure == WallPressure::symmetric)
          accelerations_loop<kPressureLiquid>(law, visc, wall, iv);
        else
          accelerations_loop<kPressureWithSolids>(law, visc, wall, iv);
      },
      law_, visc_, wall_, interfacial_);
}

template <int Dim>
TimeStepLimits Simulation<Dim>::dt_limits() const {
  const auto& ts = scene_.time;
  TimeStepLimits lim;
  lim.sound = ts.cfl_sound * h_ / (eos_.c + v_max_);
  lim.force = a_max_ > 0 ? ts.cfl_force * std::sqrt(h_ / a_max_) : kInf;
  const double nu = std::visit(
      [&](const auto& v) {
        using Vt = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<Vt, MonaghanViscosity>) return v.nu_effective(h_, eos_.c);
        if constexpr (std::is_same_v<Vt, MorrisViscosity>)
          return v.nu_effective(scene_.material.rho0);
        return 0.0;
      },
      visc_);
  lim.viscous = nu > 0 ? ts.cfl_viscous * h_ * h_ / nu : kInf;
  // The interfacial force is a drag of rate k on the first layer; the explicit
  // kick is stable for dt k < 2, and dt <= 2 cfl_viscous / k keeps it accurate.
  if (const auto* iv = std::get_if<InterfacialViscosity>(&interfacial_)) {
    const double m0 = scene_.material.rho0 * std::pow(scene_.resolution.L0, Dim);
    const double k = iv->damping_rate(m0);
    if (k > 0) lim.viscous = std::min(lim.viscous, 2.0 * ts.cfl_viscous / k);
  }
  return lim;
}

template <int Dim>
bool Simulation<Dim>::step() {
  start_solid_motion();
  dt_ = scene_.time.dt > 0 ? scene_.time.dt : dt_limits().min();
  const double half = 0.5 * dt_;
  const long n = static_cast<long>(p_.size());
  for (auto& reg : solids_) reg.offset += dt_ * reg.factor * reg.v;
  for (long i = 0; i < n; ++i) {
    if (p_.phase[i] == Phase::liquid) p_.v[i] += half * p_.a[i];
    p_.x[i] += dt_ * p_.v[i];  // solids move with their prescribed velocity
  }
  // Positions must be finite and inside before the grid is built on them.
  if (!check_state(fail_reason_, fail_detail_)) return false;
  if (scene_.density == DensityMethod::continuity) {
    cells_.build(p_, search_radius_);
    advance_density(dt_);  // x^{n+1} with v^{n+1/2}
  }
  refresh();
  for (long i = 0; i < n; ++i)
    if (p_.phase[i] == Phase::liquid) p_.v[i] += half * p_.a[i];
  t_ += dt_;
  ++steps_;
  return check_state(fail_reason_, fail_detail_);
}

template <int Dim>
void Simulation<Dim>::compute_kernel_sum() {
  kernel_sum([&](std::uint32_t j) { return p_.m[j] / p_.rho[j]; }, p_.ksum);
}

template class Simulation<2>;

}  // namespace dca::core
