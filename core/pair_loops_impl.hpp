// Definitions of the pair loops (pair_loops.hpp). Included only by the
// pair_loops_<precision>.cpp files, so each precision compiles on its own.
//
// The inner loop runs over one contiguous neighbour range and is written for the
// vectoriser: every force is a select (cond ? value : 0), never a branch, and the
// exps are inlined (fast_exp.hpp). The force loop is a fold over the enabled
// forms of the scene's force models (core/forces/force_model.hpp), compiled for
// each combination: a switched-off model is the form Off and leaves no code in
// the loop, and there is no branch or virtual call per pair.
#pragma once

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <tuple>
#include <utility>

#include "core/errors.hpp"
#include "core/fast_exp.hpp"
#include "core/pair_loops.hpp"

namespace dca::core {

// Neighbour ranges rounded up to a multiple of this many lanes (one 64-byte
// AVX-512 vector); PackedParticles::kPad covers the overrun.
template <class Real>
inline long round_up(long n) {
  constexpr long kLanes = 64 / sizeof(Real);
  return (n + kLanes - 1) / kLanes * kLanes;
}

// Each neighbour range's candidates for the particles of one cell. A row's
// particles are sorted by x (CellList::build), and so are the cell's own, so
// the particles within `radius` of particle i lie in the row's sub-range
// |x_j - x_i| <= the chord at the nearest distance between the row and the
// cell along the other axes; next(x_i) moves each sub-range forward as i
// moves along the cell (two pointers, no search). The rows two cells away
// (half-radius cells) keep 0.69 of their 2k + 1 cells' width, the others
// 0.8. The margin (1e-4 radius) keeps every pair the loop's own test in Real
// accepts. The rows behind the cell are kept only where they hold a solid
// (solids_before; none with nullptr): the loops take each pair once, from the
// particle the cell list puts first (for_each_colour below), except the pairs
// with a solid, which the force loop takes from the liquid side.
template <int Dim, class Real>
class RowWindows {
 public:
  using Ranges = typename CellList<Dim>::Ranges;
  RowWindows(const CellList<Dim>& cells, long cell, const Ranges& ranges, int nr, const Real* X0,
             const std::uint32_t* solids_before)
      : ranges_(ranges), nr_(nr), X0_(X0) {
    const double radius = cells.radius();
    for (int r = 0; r < nr; ++r) {
      b_[r] = e_[r] = ranges[r].first;
      half_[r] = -1.0;
      if (ranges[r].side == CellList<Dim>::kBehind &&
          (solids_before == nullptr ||
           solids_before[ranges[r].second] == solids_before[ranges[r].first]))
        continue;
      double s = 0;
      for (int d = 1; d < Dim; ++d) {
        const auto [clo, chi] = cells.cell_extent(cell, d);
        const double dd = std::max({0.0, ranges[r].lo[d - 1] - chi, clo - ranges[r].hi[d - 1]});
        s += dd * dd;
      }
      const double rem = radius * radius - s;
      if (rem > 0) half_[r] = std::sqrt(rem) + 1e-4 * radius;
    }
  }
  // Moves to a particle at xi0 (not below the previous one's).
  void next(Real xi0) {
    for (int r = 0; r < nr_; ++r) {
      const std::uint32_t end = ranges_[r].second;
      if (half_[r] < 0) continue;  // the row is out of reach or left out: empty
      const double xs = double(xi0) - ranges_[r].shift;
      const double lo = xs - half_[r], hi = xs + half_[r];
      std::uint32_t b = b_[r], e = e_[r];
      while (b < end && double(X0_[b]) < lo) ++b;
      e = std::max(e, b);
      while (e < end && double(X0_[e]) <= hi) ++e;
      b_[r] = b, e_[r] = e;
    }
  }
  std::uint32_t begin(int r) const { return b_[r]; }
  std::uint32_t end(int r) const { return e_[r]; }
  // Where range r's window splits for particle i into the part behind it and
  // the part ahead (CellList::Range::side): in the own row at i + 1, the
  // others wholly on one side.
  long split(int r, std::uint32_t i) const {
    switch (ranges_[r].side) {
      case CellList<Dim>::kOwnRow:
        return std::clamp<long>(long(i) + 1, b_[r], e_[r]);
      case CellList<Dim>::kAhead:
        return b_[r];
      default:
        return e_[r];
    }
  }

 private:
  const Ranges& ranges_;
  int nr_;
  const Real* X0_;
  std::array<double, CellList<Dim>::kMaxRanges> half_{};
  std::array<std::uint32_t, CellList<Dim>::kMaxRanges> b_{}, e_{};
};

// Each pair is evaluated once, by the particle of the two that the cell list
// puts first (CellList::Range::side), which adds the pair's term to its own sum
// and the reaction to the other's entry in `react`: the other's cell is its own
// or one ahead, so the tiles of one colour (CellList::colour_cells) never write
// to one particle, and run in parallel without locks. A particle's terms arrive
// colour by colour, in a fixed order: the sums are bit-identical for any
// thread count.
template <int Dim, class Fn>
void for_each_colour(const CellList<Dim>& cells, int threads, Fn&& fn) {
  const auto& list = cells.colour_cells();
#pragma omp parallel num_threads(threads)
  for (int k = 0; k < cells.colour_count(); ++k) {
    const long b = static_cast<long>(cells.colour_tile(k));
    const long e = static_cast<long>(cells.colour_tile(k + 1));
#pragma omp for schedule(dynamic, 1)
    for (long u = b; u < e; ++u)
      for (std::size_t t = cells.tile_start(u); t < cells.tile_start(u + 1); ++t) fn(t, list[t]);
  }
}

// The reactions one cell's particles give to the ranges ahead of them, summed
// in a buffer of the thread's own before they are added to the particles'
// entries (flush). A vector lane past a range's end then writes to the
// buffer's padding (the lane's term is zero), with a plain store: a masked
// store into the shared arrays cannot forward to the next particle's load of
// the same entries, and costs about as much as the pair's arithmetic
// (measured, docs/results/speed.md).
template <int Dim, class Real, int N>
class CellReactions {
 public:
  using Ranges = typename CellList<Dim>::Ranges;
  CellReactions(const Ranges& ranges, int nr) : ranges_(ranges), nr_(nr) {
    static_assert(PackedParticles<Dim, Real>::kPad * sizeof(Real) >= 64, "a vector's overrun");
    thread_local std::vector<Real> store;
    std::size_t size = 0;
    for (int r = 0; r < nr; ++r) {  // behind too: the force loop's stores are unconditional
      start_[r] = size;
      size += ranges[r].second - ranges[r].first + PackedParticles<Dim, Real>::kPad;
    }
    size_ = size;
    store.assign(N * size, Real(0));
    data_ = store.data();
  }
  // Component k's entry of particle j in range r is at(k, r)[j - first].
  Real* at(int k, int r) const { return data_ + k * size_ + start_[r]; }
  void flush(const std::array<Real*, N>& out) const {
    for (int r = 0; r < nr_; ++r) {
      if (ranges_[r].side == CellList<Dim>::kBehind) continue;
      for (int k = 0; k < N; ++k) {
        const Real* src = at(k, r);
        Real* dst = out[k] + ranges_[r].first;
        const long n = long(ranges_[r].second) - long(ranges_[r].first);
#pragma omp simd
        for (long j = 0; j < n; ++j) dst[j] += src[j];
      }
    }
  }

 private:
  const Ranges& ranges_;
  int nr_;
  std::size_t size_ = 0;
  Real* data_ = nullptr;
  std::array<std::size_t, CellList<Dim>::kMaxRanges> start_{};
};

// The density sums of one cell's particles (for_each_colour).
template <int Dim, class Real>
void density_cell(long c, const CellList<Dim>& cells, const PackedParticles<Dim, Real>& q,
                  const PairLoopSetup& s, Real* RS) {
  const Real rk2 = Real(s.support * s.support), ih2 = Real(1.0 / (s.h * s.h));
  const Real c0 = Real(s.shift0), c1 = Real(s.shift1);
  const Real* X0 = q.x[0].data();
  const Real* X1 = q.x[1].data();
  const Real* X2 = q.x[Dim - 1].data();
  const Real* M = q.m.data();
  const auto [cb, ce] = cells.cell_range(c);
  typename CellList<Dim>::Ranges ranges;
  const int nr = cells.neighbour_ranges(c, ranges);
  RowWindows<Dim, Real> rows(cells, c, ranges, nr, X0, nullptr);
  const CellReactions<Dim, Real, 1> react(ranges, nr);
  for (std::uint32_t i = cb; i < ce; ++i) {
    rows.next(X0[i]);
    const Real xi0 = X0[i], xi1 = X1[i], xi2 = X2[i], mi = M[i];
    Real sum = mi * (Real(1) - c0);  // the particle itself: W(0)
    for (int r = 0; r < nr; ++r) {
      // Signed 64-bit j: with a 32-bit unsigned index the compiler must allow
      // for wrap-around and gathers where it could load contiguously. The range
      // is rounded up to whole vectors; lanes past its end are masked (j < e).
      const Real xs0 = xi0 - Real(ranges[r].shift);  // x_i seen from a wrapped range
      const long b = rows.split(r, i), e = rows.end(r);
      if (b >= e) continue;
      const long e_pad = b + round_up<Real>(e - b);
      Real* RL = react.at(0, r);
      const long f = ranges[r].first;
#pragma omp simd reduction(+ : sum)
      for (long j = b; j < e_pad; ++j) {
        const Real dx0 = xs0 - X0[j], dx1 = xi1 - X1[j];
        const Real dx2 = Dim > 2 ? xi2 - X2[j] : Real(0);
        const Real r2 = dx0 * dx0 + dx1 * dx1 + dx2 * dx2;
        const Real sq = r2 * ih2;
        const Real wk = fast_exp(-sq) + (c1 * sq - c0);
        const Real w = ((j < e) & (r2 < rk2)) ? wk : Real(0);
        sum += M[j] * w;
        RL[j - f] += mi * w;
      }
    }
    RS[i] += sum;
  }
  react.flush({RS});
}

template <int Dim, class Real>
void density_loop(const CellList<Dim>& cells, const PackedParticles<Dim, Real>& q,
                  const PairLoopSetup& s, PairScratch<Dim, Real>& scratch,
                  std::vector<double>& rho) {
  static_assert(Dim >= 2 && Dim <= 3);
  scratch.rho_react.assign(q.m.size(), Real(0));
  Real* RS = scratch.rho_react.data();
  for_each_colour(cells, s.threads, [&](long, long c) { density_cell(c, cells, q, s, RS); });
  const long n = static_cast<long>(rho.size());
#pragma omp parallel for schedule(static) num_threads(s.threads)
  for (long i = 0; i < n; ++i) rho[i] = s.sigma * static_cast<double>(RS[i]);
}

// The pair loop of a particle is compiled at one of three levels, by how near
// the solids are (force_loop_forms below):
//  kFar:       no solid within the cell's reach (the longest of any form's wall
//              terms): the forms that act only against solids and the wall
//              branches of the others are compiled out;
//  kSolidCell: a solid within the cell's reach, but none within the reach of
//              the solid-only forms (wall repulsion, interfacial force) of this
//              particle: those are compiled out, the others' wall branches kept;
//  kSolidNear: every form.
// A form is left out only where it contributes exactly zero, so the level
// changes the cost of a particle's loop and its result only at round-off: each
// level is compiled on its own, and the compiler's contractions of the other
// sums differ between them (about 1e-14 relative in an acceleration).
inline constexpr int kFar = 0, kSolidCell = 1, kSolidNear = 2;

// Whether form G contributes at level kLevel.
template <int kLevel, class G>
constexpr bool form_on() {
  if constexpr (!G::enabled)
    return false;
  else
    return kLevel == kSolidNear || !solid_only<G>();
}

// A form with its per-particle value (begin(i), or NoLocal).
template <class G, class L>
struct Bound {
  const G& f;
  L l;
};
template <int kLevel, class G, class I>
DCA_INLINE auto bind_form(const G& g, const I& i) {
  if constexpr (form_on<kLevel, G>() && requires { g.begin(i); })
    return Bound<G, decltype(g.begin(i))>{g, g.begin(i)};
  else
    return Bound<G, NoLocal>{g, NoLocal{}};
}

template <int kLevel, class G, class I>
using BoundOf = decltype(bind_form<kLevel>(std::declval<const G&>(), std::declval<const I&>()));

// Whether an enabled form has a v_ij term or per-pair sums (checked only for
// forms on at this level: the terms are templates of the per-particle value).
template <int kLevel, class G, class I, class P>
constexpr bool has_dv_term() {
  if constexpr (!form_on<kLevel, G>())
    return false;
  else
    return requires(const BoundOf<kLevel, G, I>& b, const P& p) {
      b.f.dv_term(p, b.l);
    };
}
template <int kLevel, class G, class I, class P>
constexpr bool accumulates() {
  if constexpr (!form_on<kLevel, G>())
    return false;
  else
    return requires(const BoundOf<kLevel, G, I>& b, const P& p) {
      b.f.accumulate(p, b.l);
    };
}

template <std::size_t N>
constexpr std::size_t first_true(const std::array<bool, N>& a) {
  for (std::size_t k = 0; k < N; ++k)
    if (a[k]) return k;
  return N;
}

// The fold's steps for one bound form, inlined into the vectorised loop (a call
// left in it would stop the vectoriser, and the inliner's budget runs out in
// a unit of a few hundred instantiations).
template <int kLevel, class B, class P, class R>
DCA_INLINE void add_kernel_terms(const B& b, const P& p, R& sp, R& fv) {
  using G = std::decay_t<decltype(b.f)>;
  if constexpr (form_on<kLevel, G>()) {
    if constexpr (requires { b.f.kernel_term(p, b.l); }) sp += b.f.kernel_term(p, b.l);
    if constexpr (requires { b.f.dv_term(p, b.l); }) fv += b.f.dv_term(p, b.l);
  }
}
template <int kLevel, class B, class P, class R>
DCA_INLINE void add_dx_term(const B& b, const P& p, R& fx) {
  using G = std::decay_t<decltype(b.f)>;
  if constexpr (form_on<kLevel, G>()) {
    if constexpr (requires { b.f.dx_term(p, b.l); }) fx += b.f.dx_term(p, b.l);
  }
}
template <int kLevel, class B, class I, class A, class V>
DCA_INLINE void finish_form(const B& b, const I& it, const A& total, V& acc) {
  using G = std::decay_t<decltype(b.f)>;
  if constexpr (form_on<kLevel, G>()) {
    if constexpr (requires { b.f.finish(it, b.l, total, acc); }) b.f.finish(it, b.l, total, acc);
  }
}
template <int kLevel, class T, class P, class R, std::size_t... K>
DCA_INLINE void kernel_terms(const T& bound, const P& p, R& sp, R& fv, std::index_sequence<K...>) {
  (add_kernel_terms<kLevel>(std::get<K>(bound), p, sp, fv), ...);
}
template <int kLevel, class T, class P, class R, std::size_t... K>
DCA_INLINE void dx_terms(const T& bound, const P& p, R& fx, std::index_sequence<K...>) {
  (add_dx_term<kLevel>(std::get<K>(bound), p, fx), ...);
}
template <int kLevel, class T, class I, class A, class V, std::size_t... K>
DCA_INLINE void finish_forms(const T& bound, const I& it, const A& total, V& acc,
                             std::index_sequence<K...>) {
  (finish_form<kLevel>(std::get<K>(bound), it, total, acc), ...);
}

// den = the form's denominator, for the form that shares one with 1/r.
template <int kLevel, class G, class R>
DCA_INLINE void set_denominator(R& den, R r2, R h, R rhobar) {
  if constexpr (form_on<kLevel, G>() && shared_denominator<G>())
    den = G::denominator(r2, h, rhobar);
}

// What a particle's pair loop reads: the packed arrays and the kernel's constants.
template <int Dim, class Real>
struct LoopData {
  const Real *X0, *X1, *X2, *V0, *V1, *V2, *M, *IM, *RHO, *PR, *PW, *SOL, *WN0, *WN1, *WN2, *WD;
  const std::uint32_t* SB;  // solids_before
  Real *R0, *R1, *R2;       // the reactions (for_each_colour)
  Real rk2, ih2, gw_scale, c1, h;
  LoopData(const PackedParticles<Dim, Real>& q, const PairLoopSetup& s,
           std::array<std::vector<Real>, Dim>& react)
      : X0(q.x[0].data()),
        X1(q.x[1].data()),
        X2(q.x[Dim - 1].data()),
        V0(q.v[0].data()),
        V1(q.v[1].data()),
        V2(q.v[Dim - 1].data()),
        M(q.m.data()),
        IM(q.inv_m.data()),
        RHO(q.rho.data()),
        PR(q.pr.data()),
        PW(q.pw.data()),
        SOL(q.solid.data()),
        WN0(q.wn[0].data()),
        WN1(q.wn[1].data()),
        WN2(q.wn[Dim - 1].data()),
        WD(q.wd.data()),
        SB(q.solids_before.data()),
        R0(react[0].data()),
        R1(react[1].data()),
        R2(react[Dim - 1].data()),
        rk2(Real(s.support * s.support)),
        ih2(Real(1.0 / (s.h * s.h))),
        gw_scale(Real(-2.0 * s.sigma / (s.h * s.h))),  // grad W = gw_scale (e^{..} - c1) dx
        c1(Real(s.shift1)),
        h(Real(s.h)) {}
};

// Liquid particle i's acceleration from the pairs it takes (RowWindows::split:
// the neighbours ahead of it, and the solids behind it), with the forms of
// level kLevel; each neighbour ahead gets the reaction -(m_i / m_j) times the
// pair's term in its cell's CellReactions (solids' entries are never read).
// That holds because every form's term between two liquid
// particles is m_j times a function symmetric in i and j, times x_ij or v_ij
// (the forms with a per-particle value act only against solids, which get no
// reaction). The order of every sum below is the order of the results' bits:
// the kernel coefficient s (pressure, then artificial viscosity), fx = -m_j s
// grad W + the x_ij terms in list order, the pair's term t = fx x_ij + fv v_ij,
// a += t, then each form's finish in list order.
template <int Dim, class Real, int kLevel, class... F>
Vec<Dim> particle_force(std::uint32_t i, const typename CellList<Dim>::Ranges& ranges, int nr,
                        const RowWindows<Dim, Real>& rows,
                        const CellReactions<Dim, Real, Dim>& react, const LoopData<Dim, Real>& d,
                        const F&... forms) {
  static_assert(Dim >= 2 && Dim <= 3);
  constexpr bool kSharedVx = ((form_on<kLevel, F>() && reads_vx<F>()) || ...);
  constexpr bool kWallFrame =
      kLevel >= kSolidCell && ((form_on<kLevel, F>() && needs_wall_frame<F>()) || ...);
  using P = PairTerms<Real, (kLevel >= kSolidCell), kSharedVx>;
  using I = ParticleTerms<Real>;
  // What the enabled forms need from the pair context, and whether any
  // contributes to v_ij (else fv stays the literal 0 of a loop without).
  constexpr bool kInvR = ((form_on<kLevel, F>() && needs_inv_r<F>()) || ...);
  constexpr bool kDen = ((form_on<kLevel, F>() && shared_denominator<F>()) || ...);
  constexpr bool kDv = (has_dv_term<kLevel, F, I, P>() || ...);
  // One form at most fills the fixed accumulator slots (x0..x3, xm below): kAcc.
  constexpr std::array<bool, sizeof...(F)> kAccumulates{accumulates<kLevel, F, I, P>()...};
  constexpr std::size_t kAcc = first_true(kAccumulates);
  static_assert(std::count(kAccumulates.begin(), kAccumulates.end(), true) <= 1,
                "two forms accumulate: give the pair loop more slots");
  constexpr int kDenForms = ((form_on<kLevel, F>() && shared_denominator<F>()) + ...);
  static_assert(kDenForms <= 1, "one shared denominator per pair");

  constexpr auto kForms = std::index_sequence_for<F...>{};
  constexpr Real kBig = std::numeric_limits<Real>::max();
  const Real rk2 = d.rk2, ih2 = d.ih2, gw_scale = d.gw_scale, c1 = d.c1, h = d.h;
  const Real *X0 = d.X0, *X1 = d.X1, *X2 = d.X2, *V0 = d.V0, *V1 = d.V1, *V2 = d.V2;
  const Real *M = d.M, *IM = d.IM, *RHO = d.RHO, *PR = d.PR, *SOL = d.SOL;
  const Real *WN0 = d.WN0, *WN1 = d.WN1, *WN2 = d.WN2, *WD = d.WD;
  const Real xi0 = X0[i], xi1 = X1[i], xi2 = X2[i];
  const Real vi0 = V0[i], vi1 = V1[i], vi2 = V2[i];
  const Real mi = M[i], inv_mi = Real(1) / mi, rhoi = RHO[i], pri = PR[i], pwi = d.PW[i];
  const I it{mi, inv_mi, rhoi, pri, pwi};
  const auto bound = std::tuple{bind_form<kLevel>(forms, it)...};
  Real a0 = 0, a1s = 0, a2s = 0;        // accelerations
  Real x0 = 0, x1 = 0, x2 = 0, x3 = 0;  // a form's sums (accumulate)
  Real xm = kBig;                       // ... and its minimum
  // Each window in two parts: behind i only the solids (the liquid side takes
  // their pairs), ahead of it every particle.
  for (int part = 0; part < 2 * nr; ++part) {
    const int r = part / 2;
    const bool ahead = part % 2 == 1;
    const long split = rows.split(r, i);
    const long b = ahead ? split : long(rows.begin(r)), e = ahead ? long(rows.end(r)) : split;
    if (b >= e || (!ahead && d.SB[e] == d.SB[b])) continue;
    // Signed 64-bit j: with a 32-bit unsigned index the compiler must allow
    // for wrap-around and gathers where it could load contiguously. The range
    // is rounded up to whole vectors; lanes past its end are masked (j < e).
    const Real xs0 = xi0 - Real(ranges[r].shift);  // x_i seen from a wrapped range
    const long e_pad = b + round_up<Real>(e - b);
    Real *R0 = react.at(0, r), *R1 = react.at(1, r), *R2 = react.at(Dim - 1, r);
    const long f = ranges[r].first;
#pragma omp simd reduction(+ : a0, a1s, a2s, x0, x1, x2, x3) reduction(min : xm)
    for (long j = b; j < e_pad; ++j) {
      const Real dx0 = xs0 - X0[j], dx1 = xi1 - X1[j];
      const Real dx2 = Dim > 2 ? xi2 - X2[j] : Real(0);
      const Real r2 = dx0 * dx0 + dx1 * dx1 + dx2 * dx2;
      const Real sj = SOL[j], mj = M[j];
      const bool other = (j < e) & (r2 > Real(0)) & (ahead | (sj != Real(0)));
      const Real dv0 = vi0 - V0[j], dv1 = vi1 - V1[j];
      const Real dv2 = Dim > 2 ? vi2 - V2[j] : Real(0);
      const Real gw = gw_scale * (fast_exp(-r2 * ih2) - c1);
      // Shared quantities, computed once for the forms that need them: one
      // division for the pair force's 1/r and the artificial viscosity's
      // denominator (divisions are the slowest vector instructions here).
      const Real rhobar = Real(0.5) * (rhoi + RHO[j]);
      Real r = 0, inv_r = 0, inv_den = 0;
      if constexpr (kInvR) r = std::sqrt(r2);
      Real den = 0;
      (set_denominator<kLevel, F>(den, r2, h, rhobar), ...);
      if constexpr (kInvR && kDen) {
        const Real inv = Real(1) / (r * den);
        inv_r = inv * den, inv_den = inv * r;
      } else if constexpr (kInvR) {
        inv_r = Real(1) / r;
      } else if constexpr (kDen) {
        inv_den = Real(1) / den;
      }
      Real wn0 = 0, wn1 = 0, wn2 = 0, wd = 0;
      if constexpr (kWallFrame) {
        wn0 = WN0[j], wn1 = WN1[j], wd = WD[j];
        if constexpr (Dim > 2) wn2 = WN2[j];
      }
      const P p{mi, inv_mi, rhoi,  pri, pwi, dx0,    dx1, dx2,   r2,      dv0, dv1, dv2, other, sj,
                mj, RHO[j], PR[j], gw,  h,   rhobar, r,   inv_r, inv_den, wn0, wn1, wn2, wd};
      // -0 + x is x exactly (and folds away), so the first term sets s.
      Real sp = Real(-0.0), fv = kDv ? Real(-0.0) : Real(0);
      kernel_terms<kLevel>(bound, p, sp, fv, kForms);
      const bool in_k = other & (r2 < rk2);      // & not &&: no branch in the loop
      Real fx = in_k ? -mj * sp * gw : Real(0);  // coefficient of dx
      fv = in_k ? fv : Real(0);                  // coefficient of dv
      dx_terms<kLevel>(bound, p, fx, kForms);
      const Real t0 = fx * dx0 + fv * dv0, t1 = fx * dx1 + fv * dv1;
      const Real t2 = Dim > 2 ? fx * dx2 + fv * dv2 : Real(0);
      a0 += t0, a1s += t1, a2s += t2;
      // A solid's entry receives one too (it is never read: solids are kinematic),
      // and behind i the buffer's entries only zeros (no branch in the loop).
      {
        const Real k = (ahead & (j < e)) ? mi * IM[j] : Real(0);
        R0[j - f] -= k * t0, R1[j - f] -= k * t1;
        if constexpr (Dim > 2) R2[j - f] -= k * t2;
      }
      // Straight into the reduction variables (no capture of them).
      if constexpr (kAcc < sizeof...(F)) {
        const auto& b = std::get<kAcc>(bound);
        const auto c = b.f.accumulate(p, b.l);
        using C = decltype(c);
        static_assert(C::kValues <= 3, "give the pair loop more slots");
        x0 += c.on ? c.w : Real(0);
        if constexpr (C::kValues > 0) x1 += c.on ? c.w * c.t[0] : Real(0);
        if constexpr (C::kValues > 1) x2 += c.on ? c.w * c.t[1] : Real(0);
        if constexpr (C::kValues > 2) x3 += c.on ? c.w * c.t[2] : Real(0);
        xm = std::min(xm, c.on ? c.m : kBig);
      }
    }
  }
  Vec<Dim> acc;
  acc[0] = double(a0);
  acc[1] = double(a1s);
  if constexpr (Dim > 2) acc[2] = double(a2s);
  const WeightedSums<Real, 3> total{x0, {x1, x2, x3}, xm};
  finish_forms<kLevel>(bound, it, total, acc, kForms);
  return acc;
}

// The squared distance from particle i to the nearest solid of its cell's
// neighbour ranges; the largest Real where there is none.
template <int Dim, class Real>
Real nearest_solid_r2(std::uint32_t i, const typename CellList<Dim>::Ranges& ranges, int nr,
                      const RowWindows<Dim, Real>& rows, const PackedParticles<Dim, Real>& q,
                      const LoopData<Dim, Real>& d) {
  Real d2 = std::numeric_limits<Real>::max();
  const Real xi1 = d.X1[i], xi2 = d.X2[i];
  for (int r = 0; r < nr; ++r) {
    const long b = rows.begin(r), e = rows.end(r);
    if (!q.solids_in(b, e)) continue;
    const Real xs0 = d.X0[i] - Real(ranges[r].shift);
    const long e_pad = b + round_up<Real>(e - b);
#pragma omp simd reduction(min : d2)
    for (long j = b; j < e_pad; ++j) {
      const Real dx0 = xs0 - d.X0[j], dx1 = xi1 - d.X1[j];
      const Real dx2 = Dim > 2 ? xi2 - d.X2[j] : Real(0);
      const Real r2 = dx0 * dx0 + dx1 * dx1 + dx2 * dx2;
      const bool solid = (j < e) & (d.SOL[j] != Real(0));
      d2 = std::min(d2, solid ? r2 : std::numeric_limits<Real>::max());
    }
  }
  return d2;
}

// The particles of one cell. kNear = false: a cell with no solid within its
// reach, at kFar. kNear = true: at kSolidNear, or with kSplit particle by
// particle, at kSolidNear where a solid lies within reach2 (the solid-only
// forms' squared reach; negative: every particle) and at kSolidCell elsewhere.
template <int Dim, class Real, bool kNear, bool kSplit, class... F>
void force_cell(long cell, const CellList<Dim>& cells, const PackedParticles<Dim, Real>& q,
                const LoopData<Dim, Real>& d, Real reach2, std::vector<Vec<Dim>>& acc_out,
                const F&... forms) {
  static_assert(Dim >= 2 && Dim <= 3);
  const auto [cb, ce] = cells.cell_range(cell);
  typename CellList<Dim>::Ranges ranges;
  const int nr = cells.neighbour_ranges(cell, ranges);
  RowWindows<Dim, Real> rows(cells, cell, ranges, nr, d.X0, d.SB);
  const CellReactions<Dim, Real, Dim> react(ranges, nr);
  for (std::uint32_t i = cb; i < ce; ++i) {
    if (d.SOL[i] != Real(0)) {
      acc_out[i] = Vec<Dim>::Zero();
      continue;
    }
    rows.next(d.X0[i]);
    if constexpr (!kNear) {
      acc_out[i] = particle_force<Dim, Real, kFar>(i, ranges, nr, rows, react, d, forms...);
    } else if constexpr (!kSplit) {
      acc_out[i] = particle_force<Dim, Real, kSolidNear>(i, ranges, nr, rows, react, d, forms...);
    } else if (reach2 < Real(0) || nearest_solid_r2(i, ranges, nr, rows, q, d) <= reach2) {
      acc_out[i] = particle_force<Dim, Real, kSolidNear>(i, ranges, nr, rows, react, d, forms...);
    } else {
      acc_out[i] = particle_force<Dim, Real, kSolidCell>(i, ranges, nr, rows, react, d, forms...);
    }
  }
  if constexpr (Dim > 2)
    react.flush({d.R0, d.R1, d.R2});
  else
    react.flush({d.R0, d.R1});
}

// For each cell of colour_cells(), whether a solid lies within `reach` of it
// (the longest range of a wall-only term), judged on whole cells.
template <int Dim, class Real>
void near_solids(const CellList<Dim>& cells, const PackedParticles<Dim, Real>& q, double reach,
                 std::vector<char>& near) {
  const auto& list = cells.colour_cells();
  near.assign(list.size(), 0);
  const int window = static_cast<int>(std::ceil(reach / cells.cell_width()));
  typename CellList<Dim>::Ranges ranges;
  for (std::size_t t = 0; t < list.size(); ++t) {
    const int nr = cells.neighbour_ranges(list[t], ranges, window);
    bool solid = false;
    for (int r = 0; r < nr; ++r) solid |= q.solids_in(ranges[r].first, ranges[r].second);
    near[t] = solid;
  }
}

template <int Dim, class Real, class... F>
void force_loop_forms(const CellList<Dim>& cells, const PackedParticles<Dim, Real>& q,
                      const PairLoopSetup& s, PairScratch<Dim, Real>& scratch,
                      std::vector<Vec<Dim>>& acc_out, const F&... forms) {
  std::vector<char>& near = scratch.near;
  auto& react = scratch.react;
  // Reach of any form's wall terms (the cells' split), and of the forms that
  // act only against solids (the particles' split within near cells).
  double reach = 0, solid_only_reach = 0;
  ((reach = std::max(reach, form_solid_reach(forms))), ...);
  ((solid_only_reach = solid_only<F>() && F::enabled
                           ? std::max(solid_only_reach, form_solid_reach(forms))
                           : solid_only_reach),
   ...);
  near_solids(cells, q, reach, near);
  for (auto& a : react) a.assign(q.m.size(), Real(0));
  // The particle split pays where a solid-only form carries per-pair sums (the
  // interfacial force: five reductions and a division on every pair); the wall
  // repulsion alone costs less than the search for the nearest solid (measured,
  // docs/results/speed.md). The split looks for solids in the neighbour ranges,
  // which cover the kernel's support; a longer reach puts every particle of a
  // near cell at kSolidNear. The margin only moves particles at the bound to
  // kSolidNear (where every form is on), whatever the rounding of the square.
  using I = ParticleTerms<Real>;
  using P = PairTerms<Real, true>;
  constexpr bool kSplit = ((solid_only<F>() && accumulates<kSolidNear, F, I, P>()) || ...);
  // A per-particle value would make a liquid pair's two terms differ.
  static_assert(((!requires(const F& f, const I& i) { f.begin(i); } || solid_only<F>()) && ...),
                "a form with a per-particle value must act only against solids");
  const Real reach2 = solid_only_reach <= s.support
                          ? Real(solid_only_reach * solid_only_reach) * Real(1.001)
                          : Real(-1);
  const LoopData<Dim, Real> d(q, s, react);
  for_each_colour(cells, s.threads, [&](long t, long cell) {
    if (near[t])
      force_cell<Dim, Real, true, kSplit>(cell, cells, q, d, reach2, acc_out, forms...);
    else
      force_cell<Dim, Real, false, false>(cell, cells, q, d, reach2, acc_out, forms...);
  });
  const long n = static_cast<long>(acc_out.size());
#pragma omp parallel for schedule(static) num_threads(s.threads)
  for (long i = 0; i < n; ++i) {
    if (d.SOL[i] != Real(0)) continue;
    for (int k = 0; k < Dim; ++k) acc_out[i][k] += static_cast<double>(react[k][i]);
  }
}

// Visits model I's forms, then the next model's, down the list; the loop is
// compiled for each admissible combination (core/forces/force_model.hpp).
template <std::size_t I, class Fn, class... Done>
void dispatch_forms(const PreparedForces& forces, Fn&& fn, const Done&... done) {
  if constexpr (I == std::tuple_size_v<PreparedForces>) {
    if constexpr (admissible<Done...>())
      fn(done...);
    else
      throw SceneError("/forces", "two models of one exclusive group (e.g. two bulk viscosities)");
  } else {
    visit_forms(std::get<I>(forces),
                [&](const auto& form) { dispatch_forms<I + 1>(forces, fn, done..., form); });
  }
}

template <int Dim, class Real>
void force_loop(const CellList<Dim>& cells, const PackedParticles<Dim, Real>& q,
                const PairLoopSetup& s, const PreparedForces& forces,
                PairScratch<Dim, Real>& scratch, std::vector<Vec<Dim>>& a) {
  dispatch_forms<0>(forces, [&](const auto&... forms) {
    force_loop_forms<Dim, Real>(cells, q, s, scratch, a, forms...);
  });
}

}  // namespace dca::core
