// What every force model (core/forces/<key>.hpp) is made of, and what the list of
// models (force_models.hpp) and the fused pair loop (core/pair_loops_impl.hpp)
// read from it. A model is its scene key's class:
//   - kKey, the key under /forces, and kParams, its numeric parameters
//     (core/params.hpp); optionally kOptions, its enumerated options (EnumField);
//   - its members: the spec, a plain value that the scene parses, writes and hashes;
//   - Prepared prepare(const ForceContext&) const: the runtime state, derived
//     once per run (a std::variant of forms where the model takes several).
// A form (a Prepared or one alternative of it) is what the fused loop is compiled
// for. It says which terms it contributes, each optional:
//   kernel_term(p, l): added to the kernel coefficient s, the pair contributing
//                      -m_j s grad W (within the kernel support);
//   dv_term(p, l):     the coefficient of v_ij (within the kernel support);
//   dx_term(p, l):     a further coefficient of x_ij, masked by the form itself;
//   accumulate(p, l):  a pair's WeightedSample for a per-particle finish;
//   finish(i, l, acc, a): the particle's acceleration, after the pair sums;
//   begin(i):          a per-particle value l handed to the terms above;
// and the shared quantities it needs from the pair context (kNeedsInvR,
// kSharedDenominator, kReadsVx, kNeedsWallFrame), whether it acts only against solids
// (kSolidOnly), its
// range (neighbour search), its solid reach (near-solid cell split), its
// time-step limit (viscous_dt) and its exclusive group (kExclusive: at most one
// model of a group per scene).
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <variant>

#include "core/options.hpp"

// A form's per-pair functions are inlined into the vectorised pair loop: a call
// left there stops the vectoriser (core/pair_loops_impl.hpp).
#define DCA_INLINE [[gnu::always_inline]] inline

namespace dca::core {

// What a model's prepare() may read: the scene after mass scaling.
struct ForceContext {
  int dim = 2;
  double h = 0, L0 = 0, support = 0;  // smoothing length, spacing, kernel cut-off
  double c = 0, rho0 = 0, eta = 0;    // sound speed, reference density, material eta
  double m0 = 0;                      // lattice particle mass rho0 L0^dim
  bool solids = false;                // the scene has solid particles
};

// A switched-off model: no term, no code in the loop.
struct Off {
  static constexpr bool enabled = false;
};

// An enumerated option of a model: its table (core/options.hpp) and the member
// it sets. The JSON name is the last component of the table's key.
template <class M, class E, std::size_t N>
struct EnumField {
  const EnumOption<E, N>* option;
  E M::*field;
  constexpr std::string_view name() const {
    const std::string_view k = option->key;
    return k.substr(k.rfind('.') + 1);
  }
};
// Clang before 17 deduces no aggregate's template arguments (C++20 P1816).
template <class M, class E, std::size_t N>
EnumField(const EnumOption<E, N>*, E M::*) -> EnumField<M, E, N>;

// Particle i's quantities, the same for each of its pairs.
template <class Real>
struct ParticleTerms {
  Real mi, inv_mi, rhoi, pri, pwi;  // pri = P_i / rho_i^2, pwi = mirrored wall term
};

// One pair (i, j), computed once and read by every enabled form. kSolids: the
// cell has a solid within the solid reach (else solid-only forms are compiled out).
template <class Real, bool kSolidsIn, bool kSharedVxIn = false>
struct PairTerms {
  static constexpr bool kSolids = kSolidsIn;
  // Whether an enabled form's kernel term reads vx() (the artificial
  // viscosity): a form that also needs v_ij . x_ij then shares that value.
  static constexpr bool kSharedVx = kSharedVxIn;
  Real mi, inv_mi, rhoi, pri, pwi;  // particle i (ParticleTerms)
  Real dx0, dx1, dx2, r2;           // x_ij, r^2
  Real dv0, dv1, dv2;               // v_ij
  bool other;                       // a real neighbour (not a padding lane), r > 0
  Real sj, mj, rhoj, prj;           // solid flag (0/1), mass, density, P_j / rho_j^2
  Real gw;                          // grad_i W_ij / x_ij
  Real h, rhobar;                   // smoothing length, (rho_i + rho_j) / 2
  Real r, inv_r, inv_den;           // |x_ij|, 1/r and 1/denominator when needed
  Real wn0, wn1, wn2, wd;           // solid j's wall normal and depth, where a form needs them
  DCA_INLINE Real vx() const { return dv0 * dx0 + dv1 * dx1 + dv2 * dx2; }
};

// One pair's share of a masked weighted mean, which a form accumulates for its
// finish: where `on`, the loop adds w to the weight sum, w t[k] to sum k and
// takes the minimum of m (core/pair_loops_impl.hpp reduces them in fixed slots).
// The loop, not the form, writes `sum += on ? w * t : 0`: that is the shape
// whose rounding (one fused multiply-add) the results were made with.
template <class Real, int N>
struct WeightedSample {
  static constexpr int kValues = N;
  bool on;
  Real w;
  std::array<Real, N> t;
  Real m;
};
// What the loop hands the finish: sum of w, sums of w t[k], minimum of m.
template <class Real, int N>
struct WeightedSums {
  Real w;
  std::array<Real, N> wt;
  Real min;
};

struct NoLocal {};

namespace model_traits {
template <class T>
struct is_optional : std::false_type {};
template <class T>
struct is_optional<std::optional<T>> : std::true_type {};
template <class T>
struct is_variant : std::false_type {};
template <class... T>
struct is_variant<std::variant<T...>> : std::true_type {};
}  // namespace model_traits

// Calls f with the concrete form of a model's runtime: Off for an empty
// optional, each alternative of a variant, or what a Prepared's own
// visit_forms hands out.
template <class T, class F>
void visit_forms(const T& t, F&& f) {
  if constexpr (model_traits::is_optional<T>::value) {
    if (!t)
      f(Off{});
    else
      visit_forms(*t, f);
  } else if constexpr (model_traits::is_variant<T>::value) {
    std::visit([&](const auto& x) { visit_forms(x, f); }, t);
  } else if constexpr (requires { t.visit_forms(f); }) {
    t.visit_forms(f);
  } else {
    f(t);
  }
}

// Optional members of a form, with their defaults.
template <class F>
constexpr bool solid_only() {
  if constexpr (requires { F::kSolidOnly; })
    return F::kSolidOnly;
  else
    return false;
}
template <class F>
constexpr bool reads_vx() {
  if constexpr (requires { F::kReadsVx; })
    return F::kReadsVx;
  else
    return false;
}
template <class F>
constexpr bool needs_wall_frame() {
  if constexpr (requires { F::kNeedsWallFrame; })
    return F::kNeedsWallFrame;
  else
    return false;
}
template <class F>
constexpr bool needs_inv_r() {
  if constexpr (requires { F::kNeedsInvR; })
    return F::kNeedsInvR;
  else
    return false;
}
template <class F>
constexpr bool shared_denominator() {
  if constexpr (requires { F::kSharedDenominator; })
    return F::kSharedDenominator;
  else
    return false;
}
template <class F>
constexpr std::string_view exclusive_group() {
  if constexpr (requires { F::kExclusive; })
    return F::kExclusive;
  else
    return {};
}
template <class F>
double form_range(const F& f) {
  if constexpr (requires { f.range(); })
    return f.range();
  else
    return 0.0;
}
template <class F>
double form_solid_reach(const F& f) {
  if constexpr (requires { f.solid_reach(); })
    return f.solid_reach();
  else
    return 0.0;
}
// A form's time-step limit (s); infinite where it sets none.
template <class F>
double form_viscous_dt(const F& f, const ForceContext& ctx, double cfl_viscous) {
  if constexpr (requires { f.viscous_dt(ctx, cfl_viscous); })
    return f.viscous_dt(ctx, cfl_viscous);
  else
    return std::numeric_limits<double>::infinity();
}

// True where no two enabled forms belong to the same exclusive group (the
// combinations a scene can ask for; the loop is compiled only for these).
template <class... F>
constexpr bool admissible() {
  constexpr std::array<std::string_view, sizeof...(F)> groups{
      (F::enabled ? exclusive_group<F>() : std::string_view{})...};
  for (std::size_t a = 0; a < groups.size(); ++a)
    for (std::size_t b = a + 1; b < groups.size(); ++b)
      if (!groups[a].empty() && groups[a] == groups[b]) return false;
  return true;
}

}  // namespace dca::core
