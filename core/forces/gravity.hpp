// Uniform body force g (Eq. 20 of Bao et al., arXiv:1804.02770; docs/model.md,
// "Forces in the code": gravity): a_i += g for every liquid particle; 9.8 m/s^2 downward (-y) where
// used.
#pragma once

#include <array>
#include <string_view>

#include "core/forces/force_model.hpp"
#include "core/params.hpp"

namespace dca::core {

struct Gravity {
  static constexpr std::string_view kKey = "gravity";
  // Always in the loop (zero where the scene has none), so that the loop is not
  // compiled twice for it.
  static constexpr bool kAlwaysOn = true;
  double gx;
  double gy;
  double gz;

  static constexpr std::array<ParamSpec<Gravity>, 3> kParams{{
      {"gx", "m/s^2", 0.0, -1e4, 1e4, false, false, "x component", &Gravity::gx},
      {"gy", "m/s^2", -9.8, -1e4, 1e4, false, false, "y component (up is +y)", &Gravity::gy},
      {"gz", "m/s^2", 0.0, -1e4, 1e4, false, false, "z component (3D only)", &Gravity::gz},
  }};

  struct Prepared {
    static constexpr bool enabled = true;
    std::array<double, 3> g{0, 0, 0};
    template <class I, class L, class A, class V>
    DCA_INLINE void finish(const I&, const L&, const A&, V& acc) const {
      for (int d = 0; d < V::RowsAtCompileTime; ++d) acc[d] = g[d] + acc[d];
    }
  };
  Prepared prepare(const ForceContext&) const { return {{gx, gy, gz}}; }
};

}  // namespace dca::core
