// Free-droplet measurement (docs/model.md scene 1): gamma = P_bulk R / (Dim - 1),
// Young-Laplace (Eq. 21) with the outside at zero pressure. P_bulk is the mean of
// the EOS pressure plus the pair-force virial pressure over the bulk region
// (r < R - margin from the centroid), excluding the edge where the SPH density is
// deficient. R is the area-equivalent radius at the bulk density,
// R = (sum m / (rho_bulk pi))^(1/2) in 2D, which does not depend on how the
// surface is located. The shape error is the largest Fourier amplitude (mode >= 2)
// of the outer boundary r(phi) divided by R; r(phi) is the farthest particle in
// each angular bin (bins about 1.5 L0 wide along the perimeter).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <vector>

#include "core/particles.hpp"

namespace dca::core {

struct DropletMeasurement {
  double gamma = 0, radius = 0, pressure_bulk = 0, pressure_eos_bulk = 0, pressure_virial_bulk = 0;
  double rho_bulk = 0, shape_error = 0, kinetic_energy = 0, v_rms = 0;
  std::size_t bulk_count = 0;
};

// The area- (volume-) equivalent radius of a liquid mass at density rho.
template <int Dim>
double droplet_radius(double mass, double rho) {
  const double unit_volume = Dim == 2 ? std::numbers::pi : 4.0 / 3.0 * std::numbers::pi;
  return std::pow(mass / (rho * unit_volume), 1.0 / Dim);
}

// The liquid's centroid, mass and kinetic energy, and its bulk region: the
// liquid particles closer to the centroid than R - margin (R from the mean
// liquid density; the inner half for a drop under twice the margin; none for
// a drop no larger than half the margin). Apart so that the pair-force
// virial, the measurement's one pair loop, is computed for these alone.
template <int Dim>
struct DropletBulk {
  Vec<Dim> centre = Vec<Dim>::Zero();
  double mass = 0, kinetic_energy = 0;
  std::vector<std::uint32_t> bulk;  // particle indices, ascending
};
template <int Dim>
DropletBulk<Dim> droplet_bulk(const Particles<Dim>& p, double margin);

// Reads p.p_vir on the bulk particles only.
template <int Dim>
DropletMeasurement measure_droplet(const Particles<Dim>& p, const DropletBulk<Dim>& bulk,
                                   double L0);

}  // namespace dca::core
