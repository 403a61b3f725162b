// Laminar (physical) viscosity of Morris, Fox & Zhu (1997), J. Comput. Phys.
// 136:214, "Modeling low Reynolds number incompressible flows using SPH", Eq. 8
// (docs/model.md, "Forces in the code": laminar_viscosity):
//   dv_i/dt += sum_j m_j (eta_i + eta_j) / (rho_i rho_j) * x_ij . grad_i W_ij
//              / (r_ij^2 + 0.01 h^2) * v_ij,
// with eta the material's dynamic viscosity (/material/eta). It is not in Bao et
// al.'s model, whose only bulk dissipation is the Monaghan term; dca offers it so
// that the bulk viscosity is the eta that enters Ca and Eq. 18 (the slip channel
// checks Eq. 18 against it). solid_pairs = 0 leaves liquid-solid pairs out, so
// that a wall couples tangentially only through the interfacial viscous force.
#pragma once

#include <algorithm>
#include <array>
#include <string>
#include <string_view>
#include <tuple>
#include <variant>

#include "core/errors.hpp"

#include "core/forces/force_model.hpp"
#include "core/options.hpp"
#include "core/params.hpp"

namespace dca::core {

enum class ViscousWall { plain, navier };
inline constexpr EnumOption<ViscousWall, 2> kViscousWallOption{
    "forces.laminar_viscosity.wall",
    "wall",
    "the velocity a liquid-solid pair reads for the wall particle",
    {{{"plain", ViscousWall::plain, "the wall particle's own (prescribed) velocity"},
      {"navier", ViscousWall::navier,
       "a ghost velocity continuing the liquid's profile into the wall, Navier slip "
       "slip_length"}}}};

struct LaminarViscosity {
  static constexpr std::string_view kKey = "laminar_viscosity";
  static constexpr std::string_view kExclusive = "bulk viscosity";
  double solid_pairs;
  double slip_length;
  double min_distance_over_L0;
  ViscousWall wall = ViscousWall::plain;

  static constexpr std::array<ParamSpec<LaminarViscosity>, 3> kParams{{
      {"solid_pairs", "-", 1.0, 0.0, 1.0, false, true,
       "1: also between liquid and solid particles; 0: liquid pairs only",
       &LaminarViscosity::solid_pairs},
      {"slip_length", "m", 0.0, 0.0, 1.0, false, false,
       "wall = navier: the wall's Navier slip length Ls (0 = no slip)",
       &LaminarViscosity::slip_length},
      {"min_distance_over_L0", "L0", 0.25, 0.01, 2.0, false, false,
       "wall = navier: floor on a liquid particle's distance from the wall surface",
       &LaminarViscosity::min_distance_over_L0},
  }};
  static constexpr std::tuple kOptions{EnumField{&kViscousWallOption, &LaminarViscosity::wall}};

  template <class Given>
  void parsed(const std::string& path, const Given&) {
    if (wall == ViscousWall::navier && solid_pairs == 0)
      throw SceneError(path + "/solid_pairs",
                       "wall = navier acts through the liquid-solid pairs: allowed 1 with it");
  }
  // The navier wall's parameters are written only where it is on.
  bool written(std::string_view key) const {
    return wall != ViscousWall::plain || (key != "slip_length" && key != "min_distance_over_L0");
  }

  // The wall particle's own velocity (or none: solid_weight = 0).
  struct Plain {
    static constexpr bool enabled = true;
    static constexpr std::string_view kExclusive = "bulk viscosity";
    double eta;           // from /material/eta
    double solid_weight;  // 1: acts on liquid-solid pairs, 0: liquid pairs only

    // Coefficient s with a_i += s * v_ij for one pair; dwdr_over_r = W'(r) / r.
    template <class R>
    DCA_INLINE R coefficient(R r2, R h, R dwdr_over_r, R mj, R rhoi, R rhoj) const {
      return mj * R(2 * eta) / (rhoi * rhoj) * dwdr_over_r * r2 / (r2 + R(0.01) * h * h);
    }
    template <class P, class L>
    DCA_INLINE auto dv_term(const P& p, const L&) const {
      using R = decltype(p.r2);
      const R on = R(1) - p.sj * (R(1) - R(solid_weight));
      return on * coefficient(p.r2, p.h, p.gw, p.mj, p.rhoi, p.rhoj);
    }
    // dt <= cfl_viscous h^2 / nu with nu = eta / rho0.
    double viscous_dt(const ForceContext& ctx, double cfl_viscous) const {
      const double nu = eta / ctx.rho0;
      return nu > 0 ? cfl_viscous * ctx.h * ctx.h / nu : kInf;
    }
  };
  // Morris, Fox & Zhu (1997), Sec. 3.3, with a Navier slip: a wall particle j at
  // depth d_j below the surface carries the velocity that continues the linear
  // profile seen by liquid particle i at distance d_i above it,
  //   v_j - U = (v_i - U) (Ls - d_j) / (Ls + d_i),
  // so that u(0) - U = Ls du/dn at the surface. The pair's v_ij is then
  // (v_i - U) (d_i + d_j) / (Ls + d_i): no slip gives Morris's 1 + d_j / d_i,
  // Ls -> infinity no wall stress. The kernel support of a liquid particle near
  // the wall is so completed with a profile of the right slope, where the plain
  // wall (or none) makes the first layers carry a steeper gradient.
  // d_i = x_ij . n_j - d_j (planar wall, core/wall_frame.hpp), floored at
  // min_distance. The factor is applied to the whole v_ij: its normal part is
  // small next to a wall, which the pressure keeps impermeable.
  struct Navier : Plain {
    static constexpr bool kNeedsWallFrame = true;
    double slip = 0, d_min = 0, support = 0;
    double solid_reach() const { return support; }
    template <class P, class L>
    DCA_INLINE auto dv_term(const P& p, const L&) const {
      using R = decltype(p.r2);
      const R c = coefficient(p.r2, p.h, p.gw, p.mj, p.rhoi, p.rhoj);
      if constexpr (P::kSolids) {
        const R dn = p.dx0 * p.wn0 + p.dx1 * p.wn1 + p.dx2 * p.wn2;  // d_i + d_j
        const R di = std::max(dn - p.wd, R(d_min));
        const bool framed = (p.wn0 != R(0)) | (p.wn1 != R(0)) | (p.wn2 != R(0));
        const R f = framed ? (di + p.wd) / (R(slip) + di) : R(1);
        return p.sj != R(0) ? c * f : c;
      } else {
        return c;
      }
    }
  };
  using Prepared = std::variant<Plain, Navier>;
  Prepared prepare(const ForceContext& ctx) const {
    const Plain plain{ctx.eta, solid_pairs != 0.0 ? 1.0 : 0.0};
    if (wall == ViscousWall::plain) return plain;
    Navier n;
    static_cast<Plain&>(n) = plain;
    n.slip = slip_length;
    n.d_min = min_distance_over_L0 * ctx.L0;
    n.support = ctx.support;
    return n;
  }
};

}  // namespace dca::core
