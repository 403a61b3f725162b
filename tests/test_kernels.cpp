// Kernel properties (docs/design.md, Tests): normalisation, gradient moment, symmetry,
// in 2D and 3D, and the discrete lattice density sum at the paper's resolution.
#include <catch2/catch.hpp>

#include "tests/quadrature.hpp"

#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "core/kernels.hpp"
#include "core/particles.hpp"
#include "core/scene.hpp"
#include "core/simulation.hpp"

using dca::core::CubicSplineKernel;
using dca::core::GaussianKernel;

namespace {

using dca::test::integrate_1d;

constexpr double kPi = std::numbers::pi;

// Integrals over the disc / ball (radius = the last break) of a radial kernel, done as genuine
// Dim-dimensional quadratures: radial Gauss-Legendre times an angular rule that is
// exact for the (polynomial in x) factors used here.
//   mass:  int W dV;   moment: int x_a (grad W)_b dV, with grad W = g(r^2) x.
template <int Dim, class W, class G>
void ball_integrals(W&& w, G&& g, std::vector<double> breaks, double& mass,
                    Eigen::Matrix<double, Dim, Dim>& moment) {
  using V = Eigen::Matrix<double, Dim, 1>;
  std::vector<std::pair<V, double>> dirs;  // unit directions and their solid-angle weights
  if constexpr (Dim == 2) {
    constexpr int nphi = 24;  // trapezoid: exact for trig polynomials of degree < 24
    for (int k = 0; k < nphi; ++k) {
      const double phi = 2 * kPi * (k + 0.5) / nphi;
      dirs.push_back({V(std::cos(phi), std::sin(phi)), 2 * kPi / nphi});
    }
  } else {
    static const dca::test::GaussLegendre glmu(12);
    constexpr int nphi = 24;
    for (std::size_t i = 0; i < glmu.x.size(); ++i)
      for (int k = 0; k < nphi; ++k) {
        const double mu = glmu.x[i], s = std::sqrt(1 - mu * mu), phi = 2 * kPi * (k + 0.5) / nphi;
        dirs.push_back({V(s * std::cos(phi), s * std::sin(phi), mu), glmu.w[i] * 2 * kPi / nphi});
      }
  }
  mass = integrate_1d(
      [&](double r) {
        double s = 0;
        for (const auto& [u, wt] : dirs) s += wt * w((r * u).squaredNorm());
        return s * std::pow(r, Dim - 1);
      },
      breaks);
  moment.setZero();
  for (int a = 0; a < Dim; ++a)
    for (int b = 0; b < Dim; ++b)
      moment(a, b) = integrate_1d(
          [&](double r) {
            double s = 0;
            for (const auto& [u, wt] : dirs) {
              const V x = r * u;
              s += wt * x[a] * g(x.squaredNorm()) * x[b];
            }
            return s * std::pow(r, Dim - 1);
          },
          breaks);
}

// Mass of the untruncated Gaussian beyond q_c = r_c/h (kernels.hpp, docs/model.md Eq. 7):
//   2D: int_{q_c}^inf 2 q e^{-q^2} dq = e^{-q_c^2};
//   3D: (4/sqrt(pi)) int_{q_c}^inf q^2 e^{-q^2} dq = erfc(q_c) + (2/sqrt(pi)) q_c e^{-q_c^2}.
double gaussian_tail_mass(int dim, double qc) {
  if (dim == 2) return std::exp(-qc * qc);
  return std::erfc(qc) + 2.0 / std::sqrt(kPi) * qc * std::exp(-qc * qc);
}
// The truncated gradient moment is -(M_in - W(r_c) V_ball) I (divergence theorem:
// int_B x_a d_b W = oint x_a W n_b - delta_ab int_B W). So its deficit from -I is
//   2D: e^{-q_c^2} + q_c^2 e^{-q_c^2} = e^{-q_c^2}(1 + q_c^2),
//   3D: tail mass + (4/(3 sqrt(pi))) q_c^3 e^{-q_c^2}.
double gaussian_moment_deficit(int dim, double qc) {
  const double e = std::exp(-qc * qc);
  if (dim == 2) return e * (1 + qc * qc);
  return gaussian_tail_mass(3, qc) + 4.0 / (3.0 * std::sqrt(kPi)) * qc * qc * qc * e;
}

template <int Dim>
void check_gaussian(double cutoff_over_h) {
  const double h = 7.5e-5;  // the paper's h (3 L0); the checks are scale-free
  const GaussianKernel<Dim> k{h, cutoff_over_h};
  const double rc = k.support();
  double mass;
  Eigen::Matrix<double, Dim, Dim> mom;
  ball_integrals<Dim>([&](double r2) { return k.w(r2); },
                      [&](double r2) { return k.dwdr_over_r(r2); }, {0.0, rc}, mass, mom);
  const double qc = cutoff_over_h;
  CAPTURE(Dim, cutoff_over_h, mass, mom);
  // Tolerance: 40 panels of 10-point Gauss-Legendre integrate these smooth
  // Gaussians to ~1e-16 relative, and the angular rules are exact for the
  // polynomial direction factors; 1e-12 is a margin for summation round-off over
  // ~1e4 nodes. The smallest truncation term tested (q_c = 4: 1.1e-7 in 2D,
  // 5e-7 in 3D) is five orders above it, so the truncation is resolved.
  constexpr double tol = 1e-12;
  CHECK(mass == Approx(1.0 - gaussian_tail_mass(Dim, qc)).margin(tol).epsilon(0));
  const double expected_diag = -(1.0 - gaussian_moment_deficit(Dim, qc));
  for (int a = 0; a < Dim; ++a)
    for (int b = 0; b < Dim; ++b)
      CHECK(mom(a, b) == Approx(a == b ? expected_diag : 0.0).margin(tol).epsilon(0));
}

// The smooth cut-off: W and grad W vanish at r_c and there is no surface term, so
// the renormalised kernel integrates to one and its gradient moment is -I, both to
// quadrature round-off (the same 1e-12 margin as above).
template <int Dim>
void check_smooth_gaussian(double cutoff_over_h) {
  const double h = 7.5e-5;
  const GaussianKernel<Dim> k{h, cutoff_over_h, true};
  const double rc = k.support();
  double mass;
  Eigen::Matrix<double, Dim, Dim> mom;
  ball_integrals<Dim>([&](double r2) { return k.w(r2); },
                      [&](double r2) { return k.dwdr_over_r(r2); }, {0.0, rc}, mass, mom);
  CAPTURE(Dim, cutoff_over_h, mass, mom);
  constexpr double tol = 1e-12;
  CHECK(mass == Approx(1.0).margin(tol).epsilon(0));
  for (int a = 0; a < Dim; ++a)
    for (int b = 0; b < Dim; ++b)
      CHECK(mom(a, b) == Approx(a == b ? -1.0 : 0.0).margin(tol).epsilon(0));
  // At r_c both reach zero up to the cancellation of e^{-s} against its shift
  // (e^{-s_c} ~ 1e-4 of sigma at 3h, cancelled to ~1e-16 of that).
  CHECK(std::abs(k.w(rc * rc)) < 1e-15 * k.sigma());
  CHECK(std::abs(k.dwdr_over_r(rc * rc)) * rc < 1e-15 * k.sigma() / h);
}

template <int Dim>
void check_spline() {
  const double h = 1.0;  // scale-free
  const CubicSplineKernel<Dim> k{h, true};
  double mass;
  Eigen::Matrix<double, Dim, Dim> mom;
  ball_integrals<Dim>([&](double r2) { return k.w_r(std::sqrt(r2)); },
                      [&](double r2) {
                        const double r = std::sqrt(r2);
                        return k.dwdr(r) / r;
                      },
                      {0.0, h, 2 * h}, mass, mom);
  CAPTURE(Dim, mass, mom);
  // Compact support (W(2h) = 0, no boundary term), and with the radial panels split
  // at q = 1 the integrands are polynomials of degree <= 6 in r, which 10-point
  // Gauss-Legendre integrates exactly: only round-off (~1e-15) remains; 1e-12 margin.
  constexpr double tol = 1e-12;
  CHECK(mass == Approx(1.0).margin(tol).epsilon(0));
  for (int a = 0; a < Dim; ++a)
    for (int b = 0; b < Dim; ++b)
      CHECK(mom(a, b) == Approx(a == b ? -1.0 : 0.0).margin(tol).epsilon(0));
}

}  // namespace

TEST_CASE("GaussianKernel: 2D normalisation and gradient moment to truncation error", "[kernel]") {
  for (double qc : {2.0, 3.0, 4.0}) check_gaussian<2>(qc);
}

TEST_CASE("GaussianKernel: 3D normalisation and gradient moment to truncation error", "[kernel]") {
  for (double qc : {2.0, 3.0, 4.0}) check_gaussian<3>(qc);
}

TEST_CASE("GaussianKernel: smooth cut-off integrates to one with an exact gradient moment",
          "[kernel]") {
  for (double qc : {2.0, 3.0, 4.0}) {
    check_smooth_gaussian<2>(qc);
    check_smooth_gaussian<3>(qc);
  }
  // Truncated, the shifts are exact zeros: the loops' sums stay those of plain exp.
  CHECK(GaussianKernel<2>{7.5e-5, 3.0}.shift0() == 0.0);
  CHECK(GaussianKernel<2>{7.5e-5, 3.0}.shift1() == 0.0);
}

TEST_CASE("GaussianKernel: sigma_d matches the closed forms and W(0) = sigma_d", "[kernel]") {
  const double h = 7.5e-5;
  // Exact closed forms from docs/model.md (Eq. 7); the only error is the last-bit
  // rounding of pi^{3/2} (pow vs product), so 1e-15 relative.
  CHECK(GaussianKernel<2>{h}.sigma() == Approx(1.0 / (kPi * h * h)).epsilon(1e-15));
  CHECK(GaussianKernel<3>{h}.sigma() ==
        Approx(1.0 / (kPi * std::sqrt(kPi) * h * h * h)).epsilon(1e-15));
  CHECK(GaussianKernel<2>{h}.w(0.0) == GaussianKernel<2>{h}.sigma());
  CHECK(GaussianKernel<2>{h}.support() == Approx(3 * h).epsilon(1e-15));  // default cut-off 3h
}

TEST_CASE("GaussianKernel: dwdr_over_r is the derivative of w", "[kernel]") {
  const double h = 7.5e-5;
  for (const bool smooth : {false, true}) {
    const GaussianKernel<2> k{h, 3.0, smooth};
    for (double q : {0.1, 0.5, 1.0, 1.7, 2.5, 2.95}) {
      const double r = q * h, d = 1e-5 * h;
      const double fd = (k.w((r + d) * (r + d)) - k.w((r - d) * (r - d))) / (2 * d);
      const double analytic = k.dwdr_over_r(r * r) * r;
      CAPTURE(q, fd, analytic);
      // Central difference: truncation (d^2/6) |W'''| <= 1e-10 * 3 sigma / h and
      // round-off eps sigma / d ~ 1e-11 sigma / h; 1e-8 sigma/h covers both.
      CHECK(std::abs(fd - analytic) < 1e-8 * k.sigma() / h);
    }
  }
}

TEST_CASE("CubicSplineKernel: 2D and 3D normalisation and gradient moment to quadrature error",
          "[kernel]") {
  check_spline<2>();
  check_spline<3>();
}

TEST_CASE("CubicSplineKernel: shape is the Eq. 15 spline, C1 at q = 1, zero beyond 2", "[kernel]") {
  using K = CubicSplineKernel<2>;
  // Exact polynomial values; all are dyadic rationals except where noted, so
  // equality to 1e-15 (one rounding) is the right tolerance.
  CHECK(K::shape(0.0) == 1.0);
  CHECK(K::shape(1.0) == Approx(0.25).epsilon(1e-15));
  CHECK(K::shape(1.5) == Approx(0.25 * 0.125).epsilon(1e-15));
  CHECK(K::shape(2.0) == 0.0);
  CHECK(K::shape(2.5) == 0.0);
  CHECK(K::dshape(0.0) == 0.0);
  CHECK(K::dshape(2.0) == 0.0);
  CHECK(K::dshape(3.0) == 0.0);
  // Both branches give -0.75 at q = 1.
  CHECK(K::dshape(1.0) == Approx(-0.75).epsilon(1e-15));
  CHECK(K::dshape(std::nextafter(1.0, 2.0)) == Approx(-0.75).epsilon(1e-12));
  // dshape is the derivative of shape (central differences, d = 1e-5: truncation
  // d^2/6 |w'''| <= 1e-10 * 4.5/6 and round-off 1e-16/d = 1e-11; tolerance 1e-8).
  for (double q = 0.05; q < 2.0; q += 0.1) {
    const double d = 1e-5;
    const double fd = (K::shape(q + d) - K::shape(q - d)) / (2 * d);
    CAPTURE(q);
    CHECK(std::abs(fd - K::dshape(q)) < 1e-8);
  }
  // The dimensionless spline (the paper's alpha in joules needs w(0) = 1) vs normalised.
  CHECK(CubicSplineKernel<2>{2.0, false}.w_r(0.0) == 1.0);
  CHECK(CubicSplineKernel<2>{2.0, true}.sigma() == Approx(10.0 / (7.0 * kPi * 4.0)).epsilon(1e-15));
  CHECK(CubicSplineKernel<2>{2.0, true}.support() == 4.0);
}

TEST_CASE("Kernels: W is even and grad W antisymmetric in the pair", "[kernel]") {
  const double h = 7.5e-5;
  const GaussianKernel<2> g{h, 3.0};
  const CubicSplineKernel<2> s{h, true};
  using V = dca::core::Vec<2>;
  const std::array<V, 4> pairs_dx = {V(0.3 * h, -1.1 * h), V(-2.2 * h, 0.7 * h), V(1e-3 * h, 0.0),
                                     V(1.9 * h, 1.9 * h)};
  for (const V& dx : pairs_dx) {
    const V xi(1.234e-4, -5.6e-5), xj = xi - dx;
    const V dij = xi - xj, dji = xj - xi;
    // Both orderings compute the same r^2 (x^2 is even bit for bit), so W_ij == W_ji
    // and grad_i W_ij == -grad_j W_ji exactly: no tolerance.
    CHECK(g.w(dij.squaredNorm()) == g.w(dji.squaredNorm()));
    const V gi = g.dwdr_over_r(dij.squaredNorm()) * dij,
            gj = g.dwdr_over_r(dji.squaredNorm()) * dji;
    CHECK((gi + gj).norm() == 0.0);
    const double rij = dij.norm(), rji = dji.norm();
    CHECK(s.w_r(rij) == s.w_r(rji));
    const V si = s.dwdr(rij) / rij * dij, sj = s.dwdr(rji) / rji * dji;
    CHECK((si + sj).norm() == 0.0);
    // The gradient points from i towards j (W decreases with r).
    CHECK(gi.dot(dij) < 0.0);
  }
}

TEST_CASE("GaussianKernel: lattice sum of m W at h = 3 L0 is rho0 up to the truncation",
          "[kernel]") {
  const double L0 = 2.5e-5, rho0 = 997.0, h = 3 * L0, m = rho0 * L0 * L0;
  auto lattice_rho = [&](double cutoff_over_h) {
    const GaussianKernel<2> k{h, cutoff_over_h};
    const double rc2 = k.support() * k.support();
    const int n = static_cast<int>(std::ceil(k.support() / L0)) + 1;
    double rho = 0;
    for (int i = -n; i <= n; ++i)
      for (int j = -n; j <= n; ++j) {
        const double r2 = (i * L0) * (i * L0) + (j * L0) * (j * L0);
        if (r2 < rc2) rho += m * k.w(r2);
      }
    return rho;
  };
  // Untruncated, Poisson summation gives sum_n L0^2 W(n L0) = sum_k exp(-(2 pi k h / L0)^2 / 4)
  // = 1 + O(exp(-9 pi^2)) ~ 1 + 1e-38. With a 5h cut-off the truncated tail is
  // e^{-25} ~ 1.4e-11, so the sum is rho0 to 1e-10 relative.
  CHECK(lattice_rho(5.0) / rho0 == Approx(1.0).margin(1e-10).epsilon(0));
  // At the default 3h cut-off, the deficit is the lattice sum of the tail beyond
  // r_c, which approximates the continuous tail e^{-9} = 1.234e-4 up to the
  // lattice points near the cut circle; each of them weighs W(r_c) L0^2 =
  // e^{-9}/(9 pi) = 3.5% of that tail, and the Gauss circle-problem fluctuation is
  // a handful of points, so the deficit is within 30% of e^{-9}.
  const double deficit = 1.0 - lattice_rho(3.0) / rho0;
  CAPTURE(deficit);
  CHECK(deficit > 0.7 * std::exp(-9.0));
  CHECK(deficit < 1.3 * std::exp(-9.0));
}

TEST_CASE("Simulation: interior summation density on a lattice equals the lattice sum",
          "[kernel][density]") {
  // A 31 x 31 block: the centre particle is 15 L0 from the edge, beyond the
  // 9 L0 cut-off, so its summation density is the infinite-lattice sum.
  dca::core::Scene s;
  s.forces.pressure = dca::core::Pressure{};
  dca::core::Block b;
  b.cells = {31, 31, 1};
  s.blocks.push_back(b);
  dca::core::Simulation<2> sim(s);
  const double L0 = s.resolution.L0, h = s.resolution.h(), rho0 = s.material.rho0,
               m = rho0 * L0 * L0;
  const GaussianKernel<2> k{h, 3.0};
  // Reference: the lattice points strictly inside the cut circle, plus the ones at
  // |r| = r_c to rounding (the (9, 0)-type points and their images), which the
  // engine's strict test r^2 < r_c^2 may count or not depending on the last bit.
  double ref = 0, boundary = 0;
  const double rc2 = 9 * h * h;
  for (int i = -10; i <= 10; ++i)
    for (int j = -10; j <= 10; ++j) {
      const double dx = i * L0, dy = j * L0, r2 = dx * dx + dy * dy;
      if (std::abs(r2 - rc2) < 1e-9 * rc2)
        boundary += m * k.w(rc2);
      else if (r2 < rc2)
        ref += m * k.w(r2);
    }
  REQUIRE(boundary > 0);  // (9,0), (0,9), (-9,0), (0,-9)
  const auto& p = sim.particles();
  const double centre = 15.5 * L0;
  bool found = false;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (std::abs(p.x[i][0] - centre) < 1e-3 * L0 && std::abs(p.x[i][1] - centre) < 1e-3 * L0) {
      found = true;
      CAPTURE(p.rho[i], ref, boundary);
      // Same terms in another order, from positions whose differences round at
      // 1e-16 relative: the engine's sum lies in [ref, ref + boundary] to 1e-12
      // relative (~250 terms of round-off 1e-16 each, with a wide margin).
      CHECK(p.rho[i] >= ref * (1 - 1e-12));
      CHECK(p.rho[i] <= (ref + boundary) * (1 + 1e-12));
      // And it is rho0 up to the truncated tail (previous test): e^{-9} ~ 1.2e-4.
      CHECK(p.rho[i] / rho0 == Approx(1.0).margin(2e-4).epsilon(0));
    }
  CHECK(found);
}
