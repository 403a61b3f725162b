#include "core/forces/pair_force.hpp"

#include <cmath>
#include <numbers>

namespace dca::core {
namespace {

// Composite Simpson on [0, b]; the integrands are smooth or piecewise cubic, and
// 4096 intervals put the error far below anything the tests resolve.
template <class F>
double simpson(F&& g, double b) {
  constexpr int n = 4096;
  const double dx = b / n;
  double s = g(0.0) + g(b);
  for (int k = 1; k < n; ++k) s += g(k * dx) * (k % 2 ? 4.0 : 2.0);
  return s * dx / 3.0;
}

}  // namespace

double zero_virial_amplitude(double eps0, double eps, double rc, int dim) {
  const double i2e0 = 1.0 / (2 * eps0 * eps0), i2e = 1.0 / (2 * eps * eps);
  const double g0c = std::exp(-rc * rc * i2e0), gc = std::exp(-rc * rc * i2e);
  const double rep =
      simpson([&](double r) { return std::pow(r, dim) * (std::exp(-r * r * i2e0) - g0c); }, rc);
  const double att =
      simpson([&](double r) { return std::pow(r, dim) * (std::exp(-r * r * i2e) - gc); }, rc);
  return att / rep;
}

double mean_field_virial_per_alpha(const PreparedPairLaw& law, double L0) {
  const double n = 1.0 / (L0 * L0);
  return std::visit(
      [&](const auto& l) {
        if (l.range() <= 0.0) return 0.0;
        return n * n / 4.0 * 2.0 * std::numbers::pi *
               simpson([&](double r) { return r * r * l.f(r); }, l.range());
      },
      law);
}

ForceProfile force_profile(const PreparedPairLaw& law) {
  return std::visit(
      [](const auto& l) {
        ForceProfile fp;
        fp.range = l.range();
        if (fp.range <= 0) return fp;
        constexpr int n = 20000;
        fp.f0 = l.f(0.0);
        double prev = fp.f0;
        for (int k = 1; k < n; ++k) {
          const double r = fp.range * k / n, f = l.f(r);
          if (fp.r_zero == 0 && prev > 0 && f <= 0) fp.r_zero = r;
          if (f < fp.f_min) fp.f_min = f, fp.r_min = r;
          prev = f;
        }
        return fp;
      },
      law);
}

double mean_field_gamma_per_alpha(const PreparedPairLaw& law, double L0) {
  const double n = 1.0 / (L0 * L0);
  return std::visit(
      [&](const auto& l) {
        if (l.range() <= 0.0) return 0.0;
        return -n * n / 3.0 * simpson([&](double r) { return r * r * r * l.f(r); }, l.range());
      },
      law);
}

}  // namespace dca::core
