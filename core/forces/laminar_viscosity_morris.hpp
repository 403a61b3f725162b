// Laminar (physical) viscosity of Morris, Fox & Zhu (1997), J. Comput. Phys.
// 136:214, "Modeling low Reynolds number incompressible flows using SPH", Eq. 8:
//   dv_i/dt += sum_j m_j (eta_i + eta_j) / (rho_i rho_j) * x_ij . grad_i W_ij
//              / (r_ij^2 + 0.01 h^2) * v_ij,
// with eta the material's dynamic viscosity (/material/eta). It is not in Bao et
// al.'s model, whose only bulk dissipation is the Monaghan term; dca offers it so
// that the bulk viscosity is the eta that enters Ca and Eq. 18 (the slip channel
// checks Eq. 18 against it). solid_pairs = 0 leaves liquid-solid pairs out, so
// that a wall couples tangentially only through the interfacial viscous force.
#pragma once

#include <array>

#include "core/params.hpp"

namespace dca::core {

struct MorrisViscosity {
  static constexpr bool enabled = true;
  double solid_pairs;

  static constexpr std::array<ParamSpec<MorrisViscosity>, 1> kParams{{
      {"solid_pairs", "-", 1.0, 0.0, 1.0, false, true,
       "1: also between liquid and solid particles; 0: liquid pairs only",
       &MorrisViscosity::solid_pairs},
  }};

  double eta = 0;  // from /material/eta
  void prepare(double material_eta) { eta = material_eta; }
  bool acts_on_solids() const { return solid_pairs != 0.0; }
  // Coefficient s with a_i += s * v_ij for one pair; dwdr_over_r = W'(r) / r.
  template <class R>
  R coefficient(R r2, R h, R dwdr_over_r, R mj, R rhoi, R rhoj) const {
    return mj * R(2 * eta) / (rhoi * rhoj) * dwdr_over_r * r2 / (r2 + R(0.01) * h * h);
  }
  double nu_effective(double rho0) const { return eta / rho0; }
};

}  // namespace dca::core
