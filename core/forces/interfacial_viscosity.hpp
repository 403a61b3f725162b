// Interfacial viscous force of Bao et al. (arXiv:1804.02770), Eqs. 16-19
// (docs/model.md, "Forces in the code": interfacial_viscosity): for a liquid particle i and a solid
// particle j with r_ij <= L0,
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

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string_view>
#include <tuple>

#include "core/errors.hpp"
#include "core/forces/force_model.hpp"
#include "core/options.hpp"
#include "core/params.hpp"

namespace dca::core {

enum class InterfacialWeight { hard, first_layer };
inline constexpr EnumOption<InterfacialWeight, 2> kInterfacialWeightOption{
    "forces.interfacial_viscosity.weight",
    "weight",
    "which liquid-solid pairs carry the force",
    {{{"hard", InterfacialWeight::hard, "every solid within radius (1 + tolerance) (the paper)"},
      {"first_layer", InterfacialWeight::first_layer,
       "each first-layer liquid particle once, weighted by its nearest solid's distance"}}}};

struct InterfacialViscosity {
  static constexpr std::string_view kKey = "interfacial_viscosity";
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
  static constexpr std::tuple kOptions{
      EnumField{&kInterfacialWeightOption, &InterfacialViscosity::weight}};

  // Eq. 18 both ways (a = area_over_L0).
  static double eta_star_from_slip(double eta, double L0, double Ls, double a = 1.0) {
    return eta * L0 / (a * (L0 + 2.0 * Ls));
  }
  static double slip_from_eta_star(double eta, double L0, double eta_star, double a = 1.0) {
    if (eta_star <= 0) return std::numeric_limits<double>::infinity();
    return 0.5 * L0 * (eta / (a * eta_star) - 1.0);
  }

  // After reading: which of eta_star and slip_length the scene gave (exactly
  // one), and the layer bounds in order.
  template <class Given>
  void parsed(const std::string& path, const Given& given) {
    const bool has_eta = given("eta_star"), has_ls = given("slip_length");
    if (has_eta == has_ls)
      throw SceneError(path, "give exactly one of eta_star (Pa s) and slip_length (m)");
    slip_given = has_ls;
    if (!(layer_zero_over_L0 > layer_full_over_L0))
      throw SceneError(path + "/layer_zero_over_L0", "must exceed layer_full_over_L0");
  }
  // The scene records the quantity it gave; the other follows again on reading.
  bool written(std::string_view param) const {
    return param != (slip_given ? "eta_star" : "slip_length");
  }
  // Once the material's eta and L0 are known: the other quantity by Eq. 18.
  void resolve(const ForceContext& ctx) {
    const double a = area_over_L0;
    if (slip_given) {
      eta_star = eta_star_from_slip(ctx.eta, ctx.L0, slip_length, a);
    } else {
      slip_length = slip_from_eta_star(ctx.eta, ctx.L0, eta_star, a);
      if (slip_length < 0)
        throw SceneError("/forces/interfacial_viscosity/eta_star",
                         "eta_star above eta / area_over_L0 gives a negative slip length by "
                         "Eq. 18; allowed [0, eta / area_over_L0]");
    }
  }
  // eta* = 0 is the force switched off: not compiled into the loop at all.
  bool active() const { return eta_star > 0; }

  struct Prepared {
    static constexpr bool enabled = true;
    static constexpr bool kSolidOnly = true;
    InterfacialWeight weight = InterfacialWeight::hard;
    // The pair coefficient c = 2 a eta* (F = -c dv_t per pair or per
    // first-layer particle), the squared search radius, the layer bounds.
    double coef = 0, r2_max = 0, full = 0, zero = 0, inv_span = 0;
    double rho_max = kInf;  // interfacial only on liquid below this density
    double radius_over_L0 = 1;
    DCA_INLINE bool hard() const { return weight == InterfacialWeight::hard; }
    double range() const { return std::sqrt(r2_max); }
    double solid_reach() const { return range(); }
    // first_layer: pair weight and the layer factor s(r_min).
    template <class R>
    DCA_INLINE R pair_weight(R r) const {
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
    // A drag of rate k on the first layer: the explicit kick is stable for
    // dt k < 2, and dt <= 2 cfl_viscous / k keeps it accurate.
    double viscous_dt(const ForceContext& ctx, double cfl_viscous) const {
      const double k = damping_rate(ctx.m0);
      return k > 0 ? 2.0 * cfl_viscous / k : kInf;
    }

    // Per particle: the squared radius within which solids count, or -1 where
    // the particle is outside the scope (contact_line_density).
    template <class I>
    DCA_INLINE auto begin(const I& i) const {
      using R = decltype(i.rhoi);
      return double(i.rhoi) < rho_max ? R(r2_max) : R(-1);
    }
    // Tangential slip against a solid neighbour (Eq. 17): the loop sums w and
    // w dv_t and takes the nearest solid's r^2. hard: w = c / m_i, each pair's
    // drag summed; first_layer: w = (1 - r / layer_zero)^2.
    template <class P, class L>
    DCA_INLINE auto accumulate(const P& p, const L& r2_in) const {
      using R = decltype(p.r2);
      WeightedSample<R, 3> a;
      a.on = p.other & (p.sj != R(0)) & (p.r2 <= r2_in);
      // v_ij . x_ij: the artificial viscosity's where it is on (one value per
      // pair); else this form's own, with the product order that the results
      // were made with pinned (the compiler would fuse the other product).
      R vx;
      if constexpr (P::kSharedVx)
        vx = p.vx();
      else
        vx = std::fma(p.dv1, p.dx1, p.dv0 * p.dx0) + p.dv2 * p.dx2;
      const R n = vx / p.r2;
      a.t = {p.dv0 - n * p.dx0, p.dv1 - n * p.dx1, p.dv2 - n * p.dx2};
      a.w = hard() ? R(coef) * p.inv_mi : pair_weight(std::sqrt(p.r2));
      a.m = p.r2;
      return a;
    }
    // hard: the summed drag. first_layer: the weighted mean slip, scaled by the
    // layer factor of the nearest solid.
    template <class I, class L, class A, class V>
    DCA_INLINE void finish(const I& i, const L&, const A& a, V& acc) const {
      using R = decltype(i.mi);
      double k = 1.0;
      if (!hard())
        k = a.w > R(0) ? coef / double(i.mi) * layer_factor(std::sqrt(double(a.min))) / double(a.w)
                       : 0.0;
      acc[0] -= k * double(a.wt[0]);
      acc[1] -= k * double(a.wt[1]);
      if constexpr (V::RowsAtCompileTime > 2) acc[2] -= k * double(a.wt[2]);
    }
  };
  Prepared prepare(const ForceContext& ctx) const {
    Prepared p;
    p.weight = weight;
    p.radius_over_L0 = radius_over_L0;
    p.coef = 2.0 * area_over_L0 * eta_star;
    p.full = layer_full_over_L0 * ctx.L0;
    p.zero = layer_zero_over_L0 * ctx.L0;
    p.inv_span = 1.0 / (p.zero - p.full);
    const double r = p.hard() ? radius_over_L0 * ctx.L0 * (1.0 + tolerance) : p.zero;
    p.r2_max = r * r;
    if (contact_line_density > 0) p.rho_max = contact_line_density * ctx.rho0;
    return p;
  }
};

}  // namespace dca::core
