// The pairwise cohesion/adhesion force behind one interface: a closed set of
// named laws. The law is chosen once per run (std::visit outside the pair loop),
// so the loop is compiled per law and a switched-off force costs nothing.
#pragma once

#include <array>
#include <string>
#include <variant>

#include "core/forces/pair_liu_meakin_huang.hpp"
#include "core/forces/pair_potential.hpp"
#include "core/forces/pair_tartakovsky_panchenko.hpp"
#include "core/options.hpp"
#include "core/types.hpp"

namespace dca::core {

struct NoPairForce {
  static constexpr bool enabled = false;
  static constexpr const char* kName = "none";
  double range() const { return 0.0; }
  double f(double) const { return 0.0; }
  template <class R>
  R f_of(R, R) const {
    return R(0);
  }
};

using PairLaw = std::variant<NoPairForce, TartakovskyPanchenko, PaperPotential, LiuMeakinHuang>;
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

// Mean-field integrals of a law's force per unit alpha, f(r), at uniform number
// density n = 1/L0^2 in 2D (sharp interface, no SPH pressure):
//   virial pressure  P = (n^2 / 4) int 2 pi r^2 f dr,
//   surface tension  gamma = -(n^2 / 3) int r^3 f dr   (half-plane separation work).
double mean_field_virial_per_alpha(const PairLaw& law, double L0);

// The shape of a law's force per unit alpha, f(r) (1/m): its core value, where
// it turns from repulsive to attractive, and its deepest attraction.
struct ForceProfile {
  double f0 = 0, r_zero = 0, r_min = 0, f_min = 0, range = 0;
};
ForceProfile force_profile(const PairLaw& law);
double mean_field_gamma_per_alpha(const PairLaw& law, double L0);

}  // namespace dca::core
