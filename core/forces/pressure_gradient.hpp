// Symmetric SPH pressure gradient, Eq. 9 of Bao et al. (arXiv:1804.02770):
//   (dv_i/dt)_P = - sum_j m_j (P_i/rho_i^2 + P_j/rho_j^2) grad_i W_ij.
// Antisymmetric in (i, j), so it conserves linear momentum pair by pair.
#pragma once

namespace dca::core {

struct PressureGradient {
  // Coefficient s such that the pair contributes -m_j * s * grad_i W_ij.
  static double coefficient(double p_over_rho2_i, double p_j, double rho_j) {
    return p_over_rho2_i + p_j / (rho_j * rho_j);
  }
};

}  // namespace dca::core
