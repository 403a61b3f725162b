// Definitions of the pair loops (pair_loops.hpp). Included only by the
// pair_loops_<precision>.cpp files, so each precision compiles on its own.
//
// The inner loop runs over one contiguous neighbour range and is written for the
// vectoriser: every force is a select (cond ? value : 0), never a branch, and the
// exps are inlined (fast_exp.hpp). A switched-off force is a compile-time
// `enabled = false` and leaves no code in the loop.
#pragma once

#include <omp.h>

#include <cmath>
#include <limits>

#include "core/fast_exp.hpp"
#include "core/forces/pressure_gradient.hpp"
#include "core/pair_loops.hpp"

namespace dca::core {

// Neighbour ranges rounded up to a multiple of this many lanes (one 64-byte
// AVX-512 vector); PackedParticles::kPad covers the overrun.
template <class Real>
inline long round_up(long n) {
  constexpr long kLanes = 64 / sizeof(Real);
  return (n + kLanes - 1) / kLanes * kLanes;
}

template <int Dim, class Real>
void density_loop(const CellList<Dim>& cells, const PackedParticles<Dim, Real>& q,
                  const PairLoopSetup& s, std::vector<double>& rho) {
  static_assert(Dim >= 2 && Dim <= 3);
  const Real rk2 = Real(s.support * s.support), ih2 = Real(1.0 / (s.h * s.h));
  const Real* X0 = q.x[0].data();
  const Real* X1 = q.x[1].data();
  const Real* X2 = Dim > 2 ? q.x[Dim - 1].data() : nullptr;
  const Real* M = q.m.data();
  const long ncell = cells.cell_count();
#pragma omp parallel for schedule(dynamic, 16) num_threads(s.threads)
  for (long c = 0; c < ncell; ++c) {
    const auto [cb, ce] = cells.cell_range(c);
    if (cb == ce) continue;
    typename CellList<Dim>::Ranges ranges;
    const int nr = cells.neighbour_ranges(c, ranges);
    for (std::uint32_t i = cb; i < ce; ++i) {
      const Real xi0 = X0[i], xi1 = X1[i], xi2 = Dim > 2 ? X2[i] : Real(0);
      Real sum = 0;
      for (int r = 0; r < nr; ++r) {
        // Signed 64-bit j: with a 32-bit unsigned index the compiler must allow
        // for wrap-around and gathers where it could load contiguously. The range
        // is rounded up to whole vectors; lanes past its end are masked (j < e).
        const long b = ranges[r].first, e = ranges[r].second, e_pad = b + round_up<Real>(e - b);
#pragma omp simd reduction(+ : sum)
        for (long j = b; j < e_pad; ++j) {
          const Real dx0 = xi0 - X0[j], dx1 = xi1 - X1[j];
          Real r2 = dx0 * dx0 + dx1 * dx1;
          if constexpr (Dim > 2) {
            const Real dx2 = xi2 - X2[j];
            r2 += dx2 * dx2;
          }
          const Real w = M[j] * fast_exp(-r2 * ih2);
          sum += ((j < e) & (r2 < rk2)) ? w : Real(0);
        }
      }
      rho[i] = s.sigma * static_cast<double>(sum);
    }
  }
}

// The cells `list`; kSolids = false compiles out the terms that act only
// against solids (wall repulsion, interfacial force, mirrored pressure), for
// cells with no solid within the search radius.
template <int Dim, class Real, PressureMode PM, bool kSolids, class Law, class Visc, class Wall,
          class Iv>
void force_cells(const std::vector<long>& list, const CellList<Dim>& cells,
                 const PackedParticles<Dim, Real>& q, const PairLoopSetup& s, const Law& law,
                 const Visc& visc, const Wall& wall, const Iv& iv, std::vector<Vec<Dim>>& acc_out) {
  static_assert(Dim >= 2 && Dim <= 3);
  constexpr bool kMorris = std::is_same_v<Visc, MorrisViscosity>;
  constexpr bool kMonaghan = std::is_same_v<Visc, MonaghanViscosity>;
  const Real rk2 = Real(s.support * s.support), ih2 = Real(1.0 / (s.h * s.h));
  const Real gw_scale = Real(-2.0 * s.sigma / (s.h * s.h));  // grad W = gw_scale e^{..} dx
  const Real h = Real(s.h), c = Real(s.c);
  Real rf2 = 0, rw2 = 0, ri2 = 0, visc_solid_weight = 1;
  bool iv_hard = true;
  if constexpr (Law::enabled) rf2 = Real(law.range() * law.range());
  if constexpr (Wall::enabled) rw2 = Real(wall.range() * wall.range());
  if constexpr (Visc::enabled) visc_solid_weight = visc.acts_on_solids() ? Real(1) : Real(0);
  if constexpr (Iv::enabled) ri2 = Real(iv.r2_max), iv_hard = iv.weight == InterfacialWeight::hard;
  const Real a1 = Real(s.alpha.alpha1), da = Real(s.alpha.alpha2 - s.alpha.alpha1);
  Real iv_coef = 0;
  if constexpr (Iv::enabled) iv_coef = Real(iv.coef);
  constexpr Real kBig = std::numeric_limits<Real>::max();

  const Real* X0 = q.x[0].data();
  const Real* X1 = q.x[1].data();
  const Real* X2 = q.x[Dim - 1].data();
  const Real* V0 = q.v[0].data();
  const Real* V1 = q.v[1].data();
  const Real* V2 = q.v[Dim - 1].data();
  const Real* M = q.m.data();
  const Real* RHO = q.rho.data();
  const Real* PR = q.pr.data();
  const Real* SOL = q.solid.data();
  const long ncell = static_cast<long>(list.size());
#pragma omp parallel for schedule(dynamic, 16) num_threads(s.threads)
  for (long k = 0; k < ncell; ++k) {
    const long cell = list[k];
    const auto [cb, ce] = cells.cell_range(cell);
    typename CellList<Dim>::Ranges ranges;
    const int nr = cells.neighbour_ranges(cell, ranges);
    for (std::uint32_t i = cb; i < ce; ++i) {
      if (SOL[i] != Real(0)) {
        acc_out[i] = Vec<Dim>::Zero();
        continue;
      }
      const Real xi0 = X0[i], xi1 = X1[i], xi2 = X2[i];
      const Real vi0 = V0[i], vi1 = V1[i], vi2 = V2[i];
      const Real mi = M[i], inv_mi = Real(1) / mi, rhoi = RHO[i], pri = PR[i], pwi = q.pw[i];
      const Real iv_r2 = double(rhoi) < s.iv_rho_max ? ri2 : Real(-1);  // -1: not interfacial
      Real a0 = 0, a1s = 0, a2s = 0;                                    // accelerations
      Real sw = 0, sd0 = 0, sd1 = 0, sd2 = 0;  // first_layer: weights, weighted slip
      Real rmin2 = kBig;                       // first_layer: nearest solid
      for (int r = 0; r < nr; ++r) {
        // Signed 64-bit j: with a 32-bit unsigned index the compiler must allow
        // for wrap-around and gathers where it could load contiguously. The range
        // is rounded up to whole vectors; lanes past its end are masked (j < e).
        const long b = ranges[r].first, e = ranges[r].second, e_pad = b + round_up<Real>(e - b);
#pragma omp simd reduction(+ : a0, a1s, a2s, sw, sd0, sd1, sd2) reduction(min : rmin2)
        for (long j = b; j < e_pad; ++j) {
          const Real dx0 = xi0 - X0[j], dx1 = xi1 - X1[j];
          const Real dx2 = Dim > 2 ? xi2 - X2[j] : Real(0);
          const Real r2 = dx0 * dx0 + dx1 * dx1 + dx2 * dx2;
          const bool other = (j < e) & (r2 > Real(0));
          const Real sj = SOL[j], mj = M[j];
          const Real dv0 = vi0 - V0[j], dv1 = vi1 - V1[j];
          const Real dv2 = Dim > 2 ? vi2 - V2[j] : Real(0);
          // Kernel terms: pressure (Eq. 9) and bulk viscosity.
          const Real gw = gw_scale * fast_exp(-r2 * ih2);
          Real sp = 0;
          if constexpr (PM == PressureMode::symmetric || (PM == PressureMode::mirror && !kSolids))
            sp = PressureGradient::coefficient(pri, PR[j]);
          if constexpr (PM == PressureMode::mirror && kSolids)
            sp = sj != Real(0) ? pwi : PressureGradient::coefficient(pri, PR[j]);
          // One division for the pair force's 1/r and Monaghan's denominator:
          // divisions are the slowest vector instructions in this loop.
          Real r = 0, inv_r = 0, inv_visc = 0;
          const Real rhobar = Real(0.5) * (rhoi + RHO[j]);
          if constexpr (Law::enabled) r = std::sqrt(r2);
          if constexpr (Law::enabled && kMonaghan) {
            const Real den = MonaghanViscosity::denominator(r2, h, rhobar);
            const Real inv = Real(1) / (r * den);
            inv_r = inv * den, inv_visc = inv * r;
          } else if constexpr (Law::enabled) {
            inv_r = Real(1) / r;
          } else if constexpr (kMonaghan) {
            inv_visc = Real(1) / MonaghanViscosity::denominator(r2, h, rhobar);
          }
          Real fv = 0;  // coefficient of dv
          if constexpr (Visc::enabled) {
            const Real on = Real(1) - sj * (Real(1) - visc_solid_weight);
            if constexpr (kMorris) fv = on * visc.coefficient(r2, h, gw, mj, rhoi, RHO[j]);
            if constexpr (kMonaghan) {
              const Real vx = dv0 * dx0 + dv1 * dx1 + dv2 * dx2;
              sp += on * visc.pi_inv(vx, h, c, rhobar, inv_visc);
            }
          }
          const bool in_k = other & (r2 < rk2);      // & not &&: no branch in the loop
          Real fx = in_k ? -mj * sp * gw : Real(0);  // coefficient of dx
          fv = in_k ? fv : Real(0);
          if constexpr (Law::enabled) {
            const Real f = (a1 + sj * da) * law.f_of(r, r2) * inv_r * inv_mi;
            fx += (other & (r2 < rf2)) ? f : Real(0);
          }
          if constexpr (Wall::enabled && kSolids) {
            const Real f = wall.coefficient(r2, mi, mj);
            fx += (other & (sj != Real(0)) & (r2 < rw2)) ? f : Real(0);
          }
          a0 += fx * dx0 + fv * dv0;
          a1s += fx * dx1 + fv * dv1;
          a2s += fx * dx2 + fv * dv2;
          if constexpr (Iv::enabled && kSolids) {
            // Tangential slip against a solid neighbour (Eq. 17).
            const bool on = other & (sj != Real(0)) & (r2 <= iv_r2);
            const Real n = (dv0 * dx0 + dv1 * dx1 + dv2 * dx2) / r2;
            const Real t0 = dv0 - n * dx0, t1 = dv1 - n * dx1, t2 = dv2 - n * dx2;
            const Real w = iv_hard ? iv_coef * inv_mi : iv.pair_weight(std::sqrt(r2));
            sw += on ? w : Real(0);
            sd0 += on ? w * t0 : Real(0);
            sd1 += on ? w * t1 : Real(0);
            sd2 += on ? w * t2 : Real(0);
            rmin2 = std::min(rmin2, on ? r2 : kBig);
          }
        }
      }
      Vec<Dim> acc;
      acc[0] = s.gravity[0] + double(a0);
      acc[1] = s.gravity[1] + double(a1s);
      if constexpr (Dim > 2) acc[2] = s.gravity[2] + double(a2s);
      if constexpr (Iv::enabled && kSolids) {
        // hard: each pair's drag summed (w = coef / m_i). first_layer: the
        // weighted mean slip, scaled by the layer factor of the nearest solid.
        double k = 1.0;
        if (!iv_hard)
          k = sw > Real(0)
                  ? iv.coef / double(mi) * iv.layer_factor(std::sqrt(double(rmin2))) / double(sw)
                  : 0.0;
        acc[0] -= k * double(sd0);
        acc[1] -= k * double(sd1);
        if constexpr (Dim > 2) acc[2] -= k * double(sd2);
      }
      acc_out[i] = acc;
    }
  }
}

// Non-empty cells split by whether a solid lies within `reach` of the cell
// (the longest range of a wall-only term), judged on whole cells.
template <int Dim, class Real>
void split_cells(const CellList<Dim>& cells, const PackedParticles<Dim, Real>& q, double reach,
                 std::vector<long>& far, std::vector<long>& near) {
  far.clear(), near.clear();
  const int window = static_cast<int>(std::ceil(reach / cells.cell_width()));
  typename CellList<Dim>::Ranges ranges;
  for (long c = 0; c < cells.cell_count(); ++c) {
    const auto [cb, ce] = cells.cell_range(c);
    if (cb == ce) continue;
    const int nr = cells.neighbour_ranges(c, ranges, window);
    bool solid = false;
    for (int r = 0; r < nr; ++r) solid |= q.solids_in(ranges[r].first, ranges[r].second);
    (solid ? near : far).push_back(c);
  }
}

template <int Dim, class Real, PressureMode PM, class Law, class Visc, class Wall, class Iv>
void force_loop_impl(const CellList<Dim>& cells, const PackedParticles<Dim, Real>& q,
                     const PairLoopSetup& s, const Law& law, const Visc& visc, const Wall& wall,
                     const Iv& iv, std::vector<Vec<Dim>>& acc_out) {
  // Reused across calls, so the step loop does not allocate.
  thread_local std::vector<long> far, near;
  // Reach of the terms that act only against solids: the wall repulsion, the
  // interfacial force, and in mirror mode the pressure (the kernel support).
  double reach = 0;
  if constexpr (Wall::enabled) reach = std::max(reach, wall.range());
  if constexpr (Iv::enabled) reach = std::max(reach, iv.range());
  if constexpr (PM == PressureMode::mirror) reach = std::max(reach, s.support);
  split_cells(cells, q, reach, far, near);
  force_cells<Dim, Real, PM, false>(far, cells, q, s, law, visc, wall, iv, acc_out);
  force_cells<Dim, Real, PM, true>(near, cells, q, s, law, visc, wall, iv, acc_out);
}

template <int Dim, class Real>
void force_loop(const CellList<Dim>& cells, const PackedParticles<Dim, Real>& q,
                const PairLoopSetup& s, const PairLaw& law, const BulkViscosity& visc,
                const WallForce& wall, const InterfacialForce& iv, std::vector<Vec<Dim>>& a) {
  std::visit(
      [&](const auto& l, const auto& vi, const auto& w, const auto& ivf) {
        switch (s.pressure) {
          case PressureMode::off:
            force_loop_impl<Dim, Real, PressureMode::off>(cells, q, s, l, vi, w, ivf, a);
            break;
          case PressureMode::symmetric:
            force_loop_impl<Dim, Real, PressureMode::symmetric>(cells, q, s, l, vi, w, ivf, a);
            break;
          case PressureMode::mirror:
            force_loop_impl<Dim, Real, PressureMode::mirror>(cells, q, s, l, vi, w, ivf, a);
            break;
        }
      },
      law, visc, wall, iv);
}

}  // namespace dca::core
