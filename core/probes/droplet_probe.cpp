#include "core/probes/droplet_probe.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <vector>

namespace dca::core {

template <int Dim>
DropletBulk<Dim> droplet_bulk(const Particles<Dim>& p, double margin) {
  DropletBulk<Dim> b;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.phase[i] != Phase::liquid) continue;
    b.centre += p.m[i] * p.x[i];
    b.mass += p.m[i];
    b.kinetic_energy += 0.5 * p.m[i] * p.v[i].squaredNorm();
  }
  if (b.mass <= 0) return b;
  b.centre /= b.mass;
  // Two passes: the first radius uses the mean liquid density, the second the
  // bulk density, which the edge does not bias.
  double rho_mean = 0;
  std::size_t n_liq = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.phase[i] == Phase::liquid) rho_mean += p.rho[i], ++n_liq;
  rho_mean /= static_cast<double>(n_liq);
  // A drop no larger than half the margin (half a kernel support or so) is
  // all surface layer: no bulk pressure, so no gamma (NaN, not a number from
  // the surface layer; a 4 x 4 drop gave 0.044 N/m against 0.28). Drops
  // between that and twice the margin keep the inner-half bulk below, biased
  // but used by the plumbing tests' 12 x 12 drops.
  // (The extent, not a radius from the mean density: a drop that small has
  // a summation density far below rho0 everywhere.)
  double extent = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.phase[i] == Phase::liquid) extent = std::max(extent, (p.x[i] - b.centre).norm());
  if (extent <= 0.5 * margin) return b;
  const double r_mean = droplet_radius<Dim>(b.mass, rho_mean);
  double r_bulk = r_mean - margin;
  // A droplet smaller than twice the margin still gets a bulk: its inner half.
  if (r_bulk < 0.5 * r_mean) r_bulk = 0.5 * r_mean;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.phase[i] == Phase::liquid && (p.x[i] - b.centre).norm() < r_bulk)
      b.bulk.push_back(static_cast<std::uint32_t>(i));
  return b;
}

template <int Dim>
DropletMeasurement measure_droplet(const Particles<Dim>& p, const DropletBulk<Dim>& b, double L0) {
  using V = Vec<Dim>;
  DropletMeasurement d;
  d.kinetic_energy = b.kinetic_energy;
  if (b.mass <= 0) return d;
  const V centre = b.centre;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  d.v_rms = std::sqrt(2.0 * d.kinetic_energy / b.mass);
  if (b.bulk.empty()) {
    d.gamma = d.radius = d.pressure_bulk = nan;
    return d;
  }
  double rho_b = 0, p_eos = 0, p_vir = 0;
  for (const std::uint32_t i : b.bulk) {
    rho_b += p.rho[i];
    p_eos += p.p[i];
    p_vir += p.p_vir[i];
  }
  const std::size_t nb = b.bulk.size();
  d.bulk_count = nb;
  d.rho_bulk = rho_b / nb;
  d.pressure_eos_bulk = p_eos / nb;
  d.pressure_virial_bulk = p_vir / nb;
  d.pressure_bulk = d.pressure_eos_bulk + d.pressure_virial_bulk;
  d.radius = droplet_radius<Dim>(b.mass, d.rho_bulk);
  d.gamma = d.pressure_bulk * d.radius / (Dim - 1);

  if constexpr (Dim == 2) {
    const int nbins =
        std::clamp(static_cast<int>(2 * std::numbers::pi * d.radius / (1.5 * L0)), 16, 512);
    std::vector<double> rmax(nbins, -1.0);
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.phase[i] != Phase::liquid) continue;
      const V dx = p.x[i] - centre;
      const double phi = std::atan2(dx[1], dx[0]) + std::numbers::pi;
      const int b = std::min(nbins - 1, static_cast<int>(phi / (2 * std::numbers::pi) * nbins));
      rmax[b] = std::max(rmax[b], dx.norm());
    }
    double filled_mean = 0;
    int filled = 0;
    for (double r : rmax)
      if (r >= 0) filled_mean += r, ++filled;
    filled_mean /= std::max(filled, 1);
    for (double& r : rmax)
      if (r < 0) r = filled_mean;
    double worst = 0;
    for (int k = 2; k <= nbins / 4; ++k) {
      std::complex<double> c = 0;
      for (int b = 0; b < nbins; ++b) {
        const double phi = (b + 0.5) * 2 * std::numbers::pi / nbins;
        c += rmax[b] * std::polar(1.0, -k * phi);
      }
      worst = std::max(worst, 2.0 * std::abs(c) / nbins);
    }
    d.shape_error = worst / d.radius;
  } else {
    d.shape_error = std::numeric_limits<double>::quiet_NaN();
  }
  return d;
}

template DropletBulk<2> droplet_bulk<2>(const Particles<2>&, double);
template DropletBulk<3> droplet_bulk<3>(const Particles<3>&, double);
template DropletMeasurement measure_droplet<2>(const Particles<2>&, const DropletBulk<2>&, double);
template DropletMeasurement measure_droplet<3>(const Particles<3>&, const DropletBulk<3>&, double);

}  // namespace dca::core
