// Pair-force laws (docs/model.md, "What is known about the pair force"): shapes, the
// zero-virial amplitudes and the mean-field surface tension against closed forms
// and an independent quadrature.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/forces/pair_force.hpp"
#include "core/params.hpp"
#include "tests/quadrature.hpp"

using namespace dca::core;

namespace {

constexpr double kL0 = 2.5e-5, kH = 3 * kL0;  // Table 1 resolution

template <class F>
double quad(F&& f, std::vector<double> breaks) {
  return dca::test::integrate_1d(f, std::move(breaks), 64);
}

template <class Law>
typename Law::Prepared prepared(const Law& l) {
  return l.prepare(kH, kL0, 2);
}

// Mean-field integrals at n = 1/L0^2 (pair_force.hpp): P = (n^2/4) int 2 pi r^2 f dr,
// gamma = -(n^2/3) int r^3 f dr, by an independent quadrature.
template <class Law>
double virial_gl(const Law& l, std::vector<double> breaks) {
  const double n = 1 / (kL0 * kL0);
  return n * n / 4 * 2 * std::numbers::pi * quad([&](double r) { return r * r * l.f(r); }, breaks);
}
template <class Law>
double gamma_gl(const Law& l, std::vector<double> breaks) {
  const double n = 1 / (kL0 * kL0);
  return -n * n / 3 * quad([&](double r) { return r * r * r * l.f(r); }, breaks);
}

}  // namespace

TEST_CASE("TartakovskyPanchenko: shape, cut and shift as documented", "[pair_law]") {
  const auto tp = prepared(with_defaults<TartakovskyPanchenko>());
  const double rc = 3 * kH, eps = rc / 3.5, eps0 = eps / 2;
  CHECK(tp.range() == Approx(rc).epsilon(1e-15));
  // Formula of pair_tartakovsky_panchenko.hpp evaluated independently: F/alpha =
  // (S/L0) [A exp(-r^2/(2 eps0^2)) - exp(-r^2/(2 eps^2)) - shift]; a few roundings, 1e-13.
  auto g = [&](double r) {
    return tp.amp * std::exp(-r * r / (2 * eps0 * eps0)) - std::exp(-r * r / (2 * eps * eps));
  };
  for (double q : {0.0, 0.3, 1.0, 2.0, 2.9}) {
    const double r = q * kH;
    CAPTURE(q);
    CHECK(tp.f(r) == Approx(tp.S / kL0 * (g(r) - g(rc))).epsilon(1e-13).margin(1e-9 * tp.S / kL0));
  }
  // Shifted to zero at the cut (no force jump as pairs cross r_c): round-off of
  // the shift's subtraction only, relative to the core value f(0).
  CHECK(std::abs(tp.f(rc)) <= 1e-14 * tp.f(0.0));
  CHECK(tp.f(0.0) > 0);      // repulsive core
  CHECK(tp.f(2 * eps) < 0);  // attractive beyond
}

TEST_CASE("TartakovskyPanchenko: auto amplitude A = 7.748 and zero mean-field virial",
          "[pair_law]") {
  const auto tp = prepared(with_defaults<TartakovskyPanchenko>());
  REQUIRE(tp.A == 0.0);  // the default means "auto"
  // docs/model.md: A = 7.748 (zero mean-field virial including the cut and shift),
  // quoted to 4 digits: 0.1% covers the rounding of the quoted value.
  CHECK(tp.amp == Approx(7.748).epsilon(1e-3));
  // zero_virial_amplitude against an independent quadrature of
  // A = int r^2 (g(r) - g(r_c)) dr / int r^2 (g0(r) - g0(r_c)) dr (both smooth on
  // [0, r_c]; Simpson with 4096 intervals and Gauss-Legendre both converge to
  // ~1e-13), so 1e-10.
  const double rc = 3 * kH, eps = rc / 3.5, eps0 = eps / 2;
  auto gauss = [](double r, double e) { return std::exp(-r * r / (2 * e * e)); };
  const double att =
      quad([&](double r) { return r * r * (gauss(r, eps) - gauss(rc, eps)); }, {0, rc});
  const double rep =
      quad([&](double r) { return r * r * (gauss(r, eps0) - gauss(rc, eps0)); }, {0, rc});
  CHECK(tp.amp == Approx(att / rep).epsilon(1e-10));
  CHECK(zero_virial_amplitude(eps0, eps, rc, 2) == Approx(att / rep).epsilon(1e-10));
  // The mean-field virial vanishes, relative to its attractive part alone
  // (the same integral with A = 0), to the quadrature error ~1e-13: 1e-10.
  auto att_only = tp;
  att_only.amp = 0;
  att_only.shift = -gauss(rc, eps);
  const double p_att = mean_field_virial_per_alpha(att_only, kL0);
  const double p_tot = mean_field_virial_per_alpha(tp, kL0);
  CAPTURE(p_att, p_tot);
  REQUIRE(p_att < 0);  // attraction: negative virial pressure
  CHECK(std::abs(p_tot) <= 1e-10 * std::abs(p_att));
  // Library integral == independent quadrature (1e-10 relative).
  CHECK(p_att == Approx(virial_gl(att_only, {0, rc})).epsilon(1e-10));
}

TEST_CASE("TartakovskyPanchenko: default mean-field gamma is 0.28 N/m at alpha1 = 5.42e-4 J",
          "[pair_law]") {
  const auto tp = prepared(with_defaults<TartakovskyPanchenko>());
  const double gamma = mean_field_gamma_per_alpha(tp, kL0) * 5.42e-4;
  CAPTURE(gamma);
  // docs/model.md: S = 9.67e-4 gives mean-field gamma = 0.28 N/m. The 0.28 is quoted to
  // two digits, so +-0.005 N/m (half a unit in the last digit).
  CHECK(gamma == Approx(0.28).margin(0.005));
  // And the library's Simpson integral equals an independent quadrature (1e-10).
  CHECK(mean_field_gamma_per_alpha(tp, kL0) == Approx(gamma_gl(tp, {0, 3 * kH})).epsilon(1e-10));
  // Linear in S (it is a prefactor): doubling S doubles gamma, to round-off.
  auto tp2 = with_defaults<TartakovskyPanchenko>();
  tp2.S *= 2;
  CHECK(mean_field_gamma_per_alpha(prepared(tp2), kL0) ==
        Approx(2 * mean_field_gamma_per_alpha(tp, kL0)).epsilon(1e-14));
}

TEST_CASE("PaperPotential: mean-field gamma matches n^2 alpha (D h2^3 - C h1^3) / 4",
          "[pair_law]") {
  // For U = alpha [C w(r/h1) - D w(r/h2)] with int_0^2 q^2 w(q) dq = 1/4 (the
  // dimensionless spline), gamma = -n^2 int r^2 U dr = n^2 alpha (D h2^3 - C h1^3) / 4
  // (docs/model.md). The force has kinks in its derivative at h_k and 2 h_k, where
  // Simpson's 4096 intervals drop to O(dx^3) ~ 1e-11 relative: tolerance 1e-8.
  const double n = 1 / (kL0 * kL0);
  auto check = [&](PaperPotential pp) {
    const auto l = prepared(pp);
    const double closed = n * n * (l.D * l.h2 * l.h2 * l.h2 - l.C * l.h1 * l.h1 * l.h1) / 4;
    CAPTURE(l.C, l.D, l.h1_over_h, l.h2_over_h, closed);
    CHECK(mean_field_gamma_per_alpha(l, kL0) == Approx(closed).epsilon(1e-8));
  };
  check(with_defaults<PaperPotential>());
  auto other = with_defaults<PaperPotential>();
  other.C = 0.5;
  other.D = 1.0;
  other.h1_over_h = 0.2;
  other.h2_over_h = 0.45;
  check(other);
  // The defaults C = (h2/h1)^2 D give zero mean-field virial (int r U dr = 0):
  // relative to the virial of the attractive term alone, 1e-8 (same Simpson error).
  const auto def = prepared(with_defaults<PaperPotential>());
  CHECK(def.C == Approx(std::pow(0.5 / 0.33, 2) * def.D).epsilon(1e-15));
  auto att = def;
  att.C = 0;
  CHECK(std::abs(mean_field_virial_per_alpha(def, kL0)) <=
        1e-8 * std::abs(mean_field_virial_per_alpha(att, kL0)));
  // The force is F = -U' (positive = repulsive): check against a central difference
  // of U (step 1e-6 h: truncation ~1e-12, round-off ~1e-10 of |U'|) at points away
  // from the kinks.
  auto U = [&](double r) {
    return def.C * CubicSplineKernel<2>::shape(r / def.h1) -
           def.D * CubicSplineKernel<2>::shape(r / def.h2);
  };
  for (double q : {0.1, 0.25, 0.5, 0.8, 0.95}) {
    const double r = q * kH, d = 1e-6 * kH;
    CAPTURE(q);
    CHECK(def.f(r) == Approx(-(U(r + d) - U(r - d)) / (2 * d)).epsilon(1e-7));
  }
}

TEST_CASE("LiuMeakinHuang: auto C = (h2/h1)^3 gives zero mean-field virial in 2D", "[pair_law]") {
  const auto l = prepared(with_defaults<LiuMeakinHuang>());
  REQUIRE(l.C == 0.0);  // auto
  CHECK(l.amp == Approx(std::pow(0.5 / 0.25, 3)).epsilon(1e-15));
  CHECK(l.f(0.0) > 0);  // hard core: F(0) = S/L0 (C - 1) > 0
  CHECK(l.f(0.0) == Approx(l.S / kL0 * (l.amp - 1)).epsilon(1e-15));
  CHECK(l.f(l.range()) == 0.0);
  auto att = l;
  att.amp = 0;
  // Spline integrands (C2, piecewise cubic): Simpson error ~1e-13; tolerance 1e-9.
  CHECK(std::abs(mean_field_virial_per_alpha(l, kL0)) <=
        1e-9 * std::abs(mean_field_virial_per_alpha(att, kL0)));
  CHECK(mean_field_virial_per_alpha(att, kL0) ==
        Approx(virial_gl(att, {0, l.h1, 2 * l.h1, l.h2, 2 * l.h2})).epsilon(1e-9));
}

TEST_CASE("PairStrengths: alpha by phase pair", "[pair_law]") {
  const PairStrengths s{1.0, 2.0};
  CHECK(s.of(Phase::liquid, Phase::liquid) == 1.0);
  CHECK(s.of(Phase::liquid, Phase::solid) == 2.0);
  CHECK(s.of(Phase::solid, Phase::liquid) == 0.0);  // solids are not moved by forces
  CHECK(s.of(Phase::solid, Phase::solid) == 0.0);
}

TEST_CASE("NoPairForce: contributes nothing to the mean-field integrals", "[pair_law]") {
  const PreparedPairLaw none = NoPairForce{};
  CHECK(mean_field_virial_per_alpha(none, kL0) == 0.0);
  CHECK(mean_field_gamma_per_alpha(none, kL0) == 0.0);
}
