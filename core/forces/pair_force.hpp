// The pairwise cohesion/adhesion force behind one interface, Eqs. 13-15 of Bao et
// al. (arXiv:1804.02770) (docs/model.md, "Forces in the code": pair_force):
//   a_i += sum_j alpha_ij F(r_ij) / (m_i r_ij) x_ij,   alpha_ij by phase pair,
// with F per unit alpha one of a closed set of named laws (each in its own
// file, pair_<law>.hpp: /forces/pair_force/law). The law is chosen once per run
// (a variant visited outside the pair loop), so the loop is compiled per law.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <variant>

#include "core/forces/force_model.hpp"
#include "core/forces/pair_liu_meakin_huang.hpp"
#include "core/forces/pair_potential.hpp"
#include "core/forces/pair_tartakovsky_panchenko.hpp"
#include "core/options.hpp"
#include "core/types.hpp"

namespace dca::core {

struct NoPairForce {
  static constexpr bool enabled = false;
  static constexpr const char* kName = "none";
  using Prepared = NoPairForce;
  Prepared prepare(double, double, int) const { return {}; }
  double range() const { return 0.0; }
  double f(double) const { return 0.0; }
  template <class R>
  DCA_INLINE R f_of(R, R) const {
    return R(0);
  }
};

// The laws as the scene gives them (parameters), and as the run uses them.
using PairLaw = std::variant<NoPairForce, TartakovskyPanchenko, PaperPotential, LiuMeakinHuang>;
using PreparedPairLaw = std::variant<NoPairForce, TartakovskyPanchenko::Prepared,
                                     PaperPotential::Prepared, LiuMeakinHuang::Prepared>;
// /forces/pair_force/law: the value is the law's index in PairLaw (each name is
// its law's kName; tests/test_options.cpp checks that they agree).
inline constexpr EnumOption<std::size_t, 3> kPairLawOption{
    "forces.pair_force.law",
    "law",
    "the pair force's shape",
    {{{TartakovskyPanchenko::kName, 1,
       "Tartakovsky & Panchenko (2016), difference of two Gaussians (dca's default)"},
      {PaperPotential::kName, 2, "the paper's Eqs. 13-15, a potential of two cubic splines"},
      {LiuMeakinHuang::kName, 3, "Liu, Meakin & Huang (2006), combination of cubic splines"}}}};

// A law at smoothing length h, spacing L0 and dimension dim.
inline PreparedPairLaw prepare_law(const PairLaw& law, double h, double L0, int dim) {
  return std::visit([&](const auto& l) -> PreparedPairLaw { return l.prepare(h, L0, dim); }, law);
}

// alpha_ij by phase pair (J): liquid-liquid alpha1, liquid-solid alpha2. Rows
// for solid i are zero because solids are not moved by forces.
struct PairStrengths {
  double alpha1 = 0.0;
  double alpha2 = 0.0;
  double of(Phase i, Phase j) const {
    if (i != Phase::liquid) return 0.0;
    return j == Phase::liquid ? alpha1 : alpha2;
  }
};
struct PairStrengthParams {  // alpha1/alpha2 declared once for every law
  double alpha1, alpha2;
  static constexpr std::array<ParamSpec<PairStrengthParams>, 2> kParams{{
      {"alpha1", "J", 5.42e-4, 0.0, 1.0, false, false, "liquid-liquid strength",
       &PairStrengthParams::alpha1},
      {"alpha2", "J", 5.69e-4, 0.0, 1.0, false, false, "liquid-solid strength",
       &PairStrengthParams::alpha2},
  }};
};

struct PairForce {
  static constexpr std::string_view kKey = "pair_force";
  PairLaw law;  // holds the law's own declared parameters
  PairStrengths strengths;

  // Its parameter tables for `dca params`: the strengths, then each law's own.
  template <class F>
  static void for_each_table(F&& f) {
    f.template operator()<PairStrengthParams>("forces.pair_force");
    f.template operator()<TartakovskyPanchenko>("forces.pair_force[law=tartakovsky_panchenko]");
    f.template operator()<PaperPotential>("forces.pair_force[law=paper_potential]");
    f.template operator()<LiuMeakinHuang>("forces.pair_force[law=liu_meakin_huang]");
  }

  // The loop's form for one law: a_i += alpha_ij F(r) / (m_i r) x_ij within the
  // law's range, alpha_ij = alpha1 + s_j (alpha2 - alpha1).
  template <class Law>
  struct Form {
    static constexpr bool enabled = true;
    static constexpr bool kNeedsInvR = true;
    Law law;
    PairStrengths strengths;
    double range2;  // range^2
    double range() const { return law.range(); }
    template <class P, class L>
    DCA_INLINE auto dx_term(const P& p, const L&) const {
      using R = decltype(p.r2);
      const R rf2 = R(range2);
      const R a1 = R(strengths.alpha1), da = R(strengths.alpha2 - strengths.alpha1);
      const R f = (a1 + p.sj * da) * law.f_of(p.r, p.r2) * p.inv_r * p.inv_mi;
      return (p.other & (p.r2 < rf2)) ? f : R(0);
    }
  };
  struct Prepared {
    PreparedPairLaw law;
    PairStrengths strengths;
    template <class F>
    void visit_forms(F&& f) const {
      std::visit(
          [&](const auto& l) {
            using Law = std::decay_t<decltype(l)>;
            if constexpr (!Law::enabled)
              f(Off{});
            else
              f(Form<Law>{l, strengths, l.range() * l.range()});
          },
          law);
    }
  };
  Prepared prepare(const ForceContext& ctx) const {
    return {prepare_law(law, ctx.h, ctx.L0, ctx.dim), strengths};
  }
};

// Mean-field integrals of a law's force per unit alpha, f(r), at uniform number
// density n = 1/L0^2 in 2D (sharp interface, no SPH pressure):
//   virial pressure  P = (n^2 / 4) int 2 pi r^2 f dr,
//   surface tension  gamma = -(n^2 / 3) int r^3 f dr   (half-plane separation work).
double mean_field_virial_per_alpha(const PreparedPairLaw& law, double L0);

// The shape of a law's force per unit alpha, f(r) (1/m): its core value, where
// it turns from repulsive to attractive, and its deepest attraction.
struct ForceProfile {
  double f0 = 0, r_zero = 0, r_min = 0, f_min = 0, range = 0;
};
ForceProfile force_profile(const PreparedPairLaw& law);
double mean_field_gamma_per_alpha(const PreparedPairLaw& law, double L0);

}  // namespace dca::core
