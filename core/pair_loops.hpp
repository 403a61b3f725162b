// The two O(N x neighbours) loops of a step, on cell-sorted packed particles:
// the summation density (Eq. 6) and the accelerations (Eqs. 9-19 with the
// scene's forces). Each particle's sum is accumulated by one thread in a fixed
// order (its cell's neighbour ranges, ascending), so results are bit-identical
// for any thread count and schedule. Instantiated for double and float
// (pair_loops_double.cpp, pair_loops_float.cpp).
#pragma once

#include <array>
#include <variant>
#include <vector>

#include "core/cell_list.hpp"
#include "core/forces/artificial_viscosity.hpp"
#include "core/forces/interfacial_viscosity.hpp"
#include "core/forces/laminar_viscosity_morris.hpp"
#include "core/forces/pair_force.hpp"
#include "core/forces/wall_repulsion.hpp"
#include "core/packed_particles.hpp"

namespace dca::core {

using BulkViscosity = std::variant<NoViscosity, MonaghanViscosity, MorrisViscosity>;
using WallForce = std::variant<NoWallForce, MonaghanKajtarWall>;
using InterfacialForce = std::variant<NoInterfacialViscosity, InterfacialViscosity>;

// How the pressure term treats a pair: off (tests), liquid pairs only or with
// solid neighbours symmetric, or with solids mirrored (2 max(P_i,0)/rho_i^2).
enum class PressureMode { off, symmetric, mirror };

struct PairLoopSetup {
  double h = 0, support = 0, sigma = 0;  // Gaussian kernel: W = sigma exp(-r^2/h^2), r < support
  double c = 0;                          // sound speed (Monaghan's cbar)
  std::array<double, 3> gravity{0, 0, 0};
  PairStrengths alpha;
  double iv_rho_max = 0;  // interfacial force only on liquid below this density
  PressureMode pressure = PressureMode::symmetric;
  int threads = 1;
};

// rho_i = sum_j m_j W_ij over every particle (self included).
template <int Dim, class Real>
void density_loop(const CellList<Dim>& cells, const PackedParticles<Dim, Real>& q,
                  const PairLoopSetup& s, std::vector<double>& rho);

// Accelerations of the liquid particles (solids get zero: they are kinematic).
template <int Dim, class Real>
void force_loop(const CellList<Dim>& cells, const PackedParticles<Dim, Real>& q,
                const PairLoopSetup& s, const PairLaw& law, const BulkViscosity& visc,
                const WallForce& wall, const InterfacialForce& iv, std::vector<Vec<Dim>>& a);

}  // namespace dca::core
