// The two O(N x neighbours) loops of a step, on cell-sorted packed particles:
// the summation density (Eq. 6) and the accelerations (Eqs. 9-20 with the
// scene's forces, core/forces/force_models.hpp). Each pair is evaluated once
// and its reaction added to the other particle, tiles of cells colour by
// colour (CellList::colour_cells), so that each particle's terms arrive in a
// fixed order: results are bit-identical for any thread count and schedule.
// Instantiated for double and float (pair_loops_double.cpp, pair_loops_float.cpp).
#pragma once

#include <vector>

#include "core/cell_list.hpp"
#include "core/forces/force_models.hpp"
#include "core/packed_particles.hpp"

namespace dca::core {

struct PairLoopSetup {
  // Gaussian kernel: W = sigma (exp(-s) + shift1 s - shift0), s = r^2/h^2, r < support
  // (shifts zero when truncated: the sums are then bit-identical to plain exp).
  double h = 0, support = 0, sigma = 0, shift0 = 0, shift1 = 0;
  int threads = 1;
};

// rho_i = sum_j m_j W_ij over every particle (self included).
template <int Dim, class Real>
void density_loop(const CellList<Dim>& cells, const PackedParticles<Dim, Real>& q,
                  const PairLoopSetup& s, PairScratch<Dim, Real>& scratch,
                  std::vector<double>& rho);

// Accelerations of the liquid particles (solids get zero: they are kinematic).
template <int Dim, class Real>
void force_loop(const CellList<Dim>& cells, const PackedParticles<Dim, Real>& q,
                const PairLoopSetup& s, const PreparedForces& forces,
                PairScratch<Dim, Real>& scratch, std::vector<Vec<Dim>>& a);

}  // namespace dca::core
