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
  const double rep = simpson([&](double r) { return std::pow(r, dim) * (std::exp(-r * r * i2e0) - g0c); }, rc);
  const double att = simpson([&](double r) { return std::pow(r, dim) * (std::exp(-r * r * i2e) - gc); }, rc);
  return att / rep;
}

double mean_field_virial_per_alpha(const PairLaw& law, double L0) {
  const double n = 1.0 / (L0 * L0);
  return std::visit(
      [&](const auto& l) {
        if (l.range() <= 0.0) return 0.0;
        return n * n / 4.0 * 2.0 * std::numbers::pi * simpson([&](double r) { return r * r * l.f(r); }, l.range());
      },
      law);
}

double mean_field_gamma_per_alpha(const PairLaw& law, double L0) {
  const double n = 1.0 / (L0 * L0);
  return std::visit(
      [&](const auto& l) {
        if (l.range() <= 0.0) return 0.0;
        return -n * n / 3.0 * simpson([&](double r) { return r * r * r * l.f(r); }, l.range());
      },
      law);
}

}  // namespace dca::core
