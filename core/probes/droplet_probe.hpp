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

#include <cstddef>

#include "core/particles.hpp"

namespace dca::core {

struct DropletMeasurement {
  double gamma = 0, radius = 0, pressure_bulk = 0, pressure_eos_bulk = 0, pressure_virial_bulk = 0;
  double rho_bulk = 0, shape_error = 0, kinetic_energy = 0, v_rms = 0;
  std::size_t bulk_count = 0;
};

template <int Dim>
DropletMeasurement measure_droplet(const Particles<Dim>& p, double margin, double L0);

}  // namespace dca::core
