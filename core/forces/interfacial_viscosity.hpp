// Interfacial viscous force of Bao et al. (arXiv:1804.02770), Eqs. 16-19
// (docs/model.md): for a liquid particle i and a solid particle j with r_ij <= L0,
//   F_ij = -S eta* dv_t / (L0 / 2),   dv_t = dv - (dv . x_ij) x_ij / r_ij^2,
// dv = v_i - v_j, S = L0 the contact length per unit depth in 2D, and eta* the
// apparent interfacial viscosity, from a slip length Ls by Eq. 18:
//   eta* = eta L0 / (L0 + 2 Ls)   <=>   Ls = (L0 / 2) (eta / eta* - 1).
// Eq. 18 follows from a Navier slip plane midway between the solid and the first
// liquid layer: the force per wall length, eta* (u_1 - U) / (L0 / 2), equals the
// bulk stress eta du/dy with u_1 - U = (Ls + L0 / 2) du/dy. With S = a L0
// (area_over_L0 = a) the relation reads a eta* = eta L0 / (L0 + 2 Ls).
//
// What the paper leaves open is a scene option (weight):
//  - hard (the paper): every solid j with r_ij <= radius (1 + tolerance). On a
//    square lattice the nearest wall particle sits at exactly L0, so the test
//    needs a tolerance; 1e-3 (relative) by default. docs/model.md measured that the
//    equilibrium stand-off of the first layer varies 0.8-1.25 L0, so this test
//    switches on and off per particle and step.
//  - first_layer: every liquid particle of the first layer gets the force once,
//    whatever its stand-off: F_i = -S eta* s(r_min) <dv_t> / (L0 / 2), with
//    <dv_t> the mean of dv_t over the solids within layer_zero, weighted
//    (1 - r / layer_zero)^2, and s = 1 for a nearest solid r_min <= layer_full,
//    falling linearly to 0 at layer_zero (the second layer sits near 2 L0).
// Which liquid particles count as interfacial (scope): the whole wetted wall
// (contact_line_density = 0, the paper as written), or only those near the
// contact line: liquid whose summation density rho_i / rho0 is below
// contact_line_density. Next to a wall the solids fill the kernel, so away from
// the free surface rho_i / rho0 >= 1 (the pair force compresses the bulk by ~5 %);
// within about a kernel radius (3 h) of the free surface it drops below 1.
// Solid particles are kinematic in dca (prescribed velocity), so the reaction on
// the solid changes no motion; it is the wall's drag, which probes may measure.
#pragma once

#include <array>
#include <cmath>
#include <limits>

#include "core/options.hpp"
#include "core/params.hpp"

namespace dca::core {

struct NoInterfacialViscosity {
  static constexpr bool enabled = false;
};

enum class InterfacialWeight { hard, first_layer };
inline constexpr EnumOption<InterfacialWeight, 2> kInterfacialWeightOption{
    "forces.interfacial_viscosity.weight",
    "weight",
    "which liquid-solid pairs carry the force",
    {{{"hard", InterfacialWeight::hard, "every solid within radius (1 + tolerance) (the paper)"},
      {"first_layer", InterfacialWeight::first_layer,
       "each first-layer liquid particle once, weighted by its nearest solid's distance"}}}};

struct InterfacialViscosity {
  static constexpr bool enabled = true;
  // Exactly one of eta_star and slip_length is given; the other follows from
  // Eq. 18 when the scene is read (both are recorded).
  double eta_star;
  double slip_length;
  double radius_over_L0, tolerance, area_over_L0, layer_full_over_L0, layer_zero_over_L0;
  double contact_line_density;
  InterfacialWeight weight = InterfacialWeight::hard;
  bool slip_given = false;  // the scene gave slip_length (recorded as given)

  static constexpr std::array<ParamSpec<InterfacialViscosity>, 8> kParams{{
      {"eta_star", "Pa s", 0.0, 0.0, 1e3, false, false,
       "apparent interfacial viscosity (or give slip_length)", &InterfacialViscosity::eta_star},
      {"slip_length", "m", kInf, 0.0, kInf, false, false,
       "slip length Ls, converted by Eq. 18 (or give eta_star)",
       &InterfacialViscosity::slip_length},
      {"radius_over_L0", "L0", 1.0, 0.0, 10.0, true, false,
       "hard weight: interaction radius (paper: L0)", &InterfacialViscosity::radius_over_L0},
      {"tolerance", "-", 1e-3, 0.0, 0.5, false, false,
       "hard weight: relative tolerance on the radius (lattice neighbours at exactly L0)",
       &InterfacialViscosity::tolerance},
      {"area_over_L0", "L0", 1.0, 0.0, 100.0, true, false,
       "contact length S / L0 per unit depth (paper: 1)", &InterfacialViscosity::area_over_L0},
      {"layer_full_over_L0", "L0", 1.3, 0.0, 10.0, true, false,
       "first_layer weight: full force up to this nearest-solid distance",
       &InterfacialViscosity::layer_full_over_L0},
      {"layer_zero_over_L0", "L0", 1.7, 0.0, 10.0, true, false,
       "first_layer weight: no force beyond this nearest-solid distance",
       &InterfacialViscosity::layer_zero_over_L0},
      {"contact_line_density", "-", 0.0, 0.0, 2.0, false, false,
       "scope: 0 = the whole wetted wall; > 0 = only liquid with rho / rho0 below this",
       &InterfacialViscosity::contact_line_density},
  }};

  // Eq. 18 both ways (a = area_over_L0).
  static double eta_star_from_slip(double eta, double L0, double Ls, double a = 1.0) {
    return eta * L0 / (a * (L0 + 2.0 * Ls));
  }
  static double slip_from_eta_star(double eta, double L0, double eta_star, double a = 1.0) {
    if (eta_star <= 0) return std::numeric_limits<double>::infinity();
    return 0.5 * L0 * (eta / (a * eta_star) - 1.0);
  }

  // Set by prepare(): the pair coefficient c = 2 a eta* (F = -c dv_t per pair or
  // per first-layer particle) and the squared search radius.
  double coef = 0, r2_max = 0, full = 0, zero = 0, inv_span = 0;
  void prepare(double L0) {
    coef = 2.0 * area_over_L0 * eta_star;
    full = layer_full_over_L0 * L0;
    zero = layer_zero_over_L0 * L0;
    inv_span = 1.0 / (zero - full);
    const double r =
        weight == InterfacialWeight::hard ? radius_over_L0 * L0 * (1.0 + tolerance) : zero;
    r2_max = r * r;
  }
  double range() const { return std::sqrt(r2_max); }
  // first_layer: pair weight and the layer factor s(r_min).
  template <class R>
  R pair_weight(R r) const {
    const R t = R(1) - r / R(zero);
    return t * t;
  }
  double layer_factor(double r_min) const {
    if (r_min <= full) return 1.0;
    if (r_min >= zero) return 0.0;
    return (zero - r_min) * inv_span;
  }
  // Largest damping rate coef * n / m the force can put on one particle: the
  // explicit step needs dt * rate well below 2. hard counts the solids a particle
  // can have within the radius (2 for radius <= sqrt(2) L0 on a square lattice).
  double damping_rate(double m0) const {
    const double n = weight == InterfacialWeight::first_layer
                         ? 1.0
                         : std::max(2.0, 3.14159 * radius_over_L0 * radius_over_L0);
    return coef * n / m0;
  }
};

}  // namespace dca::core
