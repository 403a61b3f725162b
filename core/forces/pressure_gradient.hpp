// Symmetric SPH pressure gradient, Eq. 9 of Bao et al. (arXiv:1804.02770):
//   (dv_i/dt)_P = - sum_j m_j (P_i/rho_i^2 + P_j/rho_j^2) grad_i W_ij.
// Antisymmetric in (i, j), so it conserves linear momentum pair by pair.
#pragma once

namespace dca::core {

struct PressureGradient {
  // Coefficient s such that the pair contributes -m_j * s * grad_i W_ij, from
  // the per-particle terms P/rho^2 (computed once per particle, not per pair).
  template <class R>
  static R coefficient(R p_over_rho2_i, R p_over_rho2_j) {
    return p_over_rho2_i + p_over_rho2_j;
  }
};

}  // namespace dca::core
