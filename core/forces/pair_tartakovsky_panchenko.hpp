// Gaussian-shaped pairwise force after Tartakovsky & Panchenko (2016),
// J. Comput. Phys. 305:1119, "Pairwise force SPH model for real fluid flows...":
//   F_ij = S (alpha_ij / L0) [ A exp(-r^2 / (2 eps0^2)) - exp(-r^2 / (2 eps^2)) ] r_hat_ij
// (positive = repulsive), cut at r_c and shifted so that F(r_c) = 0. dca's default
// law: its range (r_c = 3h = 9 L0) is smooth on the particle scale, so the
// droplet flows as a liquid where the paper's short-range spline freezes
// (docs/model.md, "What is known about the pair force"). A = 0 (the default) means
// "choose A so that the mean-field virial at uniform density vanishes", which
// leaves the bulk pressure to the equation of state (A = 7.748 at the defaults).
#pragma once

#include <array>
#include <cmath>

#include "core/fast_exp.hpp"
#include "core/params.hpp"

namespace dca::core {

double zero_virial_amplitude(double eps0, double eps, double rc, int dim);

struct TartakovskyPanchenko {
  static constexpr const char* kName = "tartakovsky_panchenko";
  double S;
  double A;
  double cutoff_over_h;
  double eps_over_cutoff;
  double eps0_over_eps;

  static constexpr std::array<ParamSpec<TartakovskyPanchenko>, 5> kParams{{
      {"S", "-", 9.67e-4, 0.0, 1e6, false, false,
       "strength (mean-field gamma = 0.28 N/m at alpha1 = 5.42e-4 J)", &TartakovskyPanchenko::S},
      {"A", "-", 0.0, 0.0, 1e6, false, false,
       "repulsive amplitude; 0 = zero mean-field virial (auto)", &TartakovskyPanchenko::A},
      {"cutoff_over_h", "-", 3.0, 0.0, 10.0, true, false, "force cut-off r_c / h",
       &TartakovskyPanchenko::cutoff_over_h},
      {"eps_over_cutoff", "-", 1.0 / 3.5, 0.0, 1.0, true, false, "attractive width eps / r_c",
       &TartakovskyPanchenko::eps_over_cutoff},
      {"eps0_over_eps", "-", 0.5, 0.0, 1.0, true, false, "repulsive width eps0 / eps",
       &TartakovskyPanchenko::eps0_over_eps},
  }};

  // The law at smoothing length h, spacing L0 and dimension dim: its parameters
  // and what follows from them.
  struct Prepared;
  Prepared prepare(double h, double L0, int dim) const;
};

struct TartakovskyPanchenko::Prepared : TartakovskyPanchenko {
  static constexpr bool enabled = true;
  double rc = 0, inv2e0 = 0, inv2e = 0, amp = 0, shift = 0, scale = 0;
  double range() const { return rc; }
  // Force per unit alpha (1/m), positive = repulsive.
  double f(double r) const { return f_r2(r * r); }
  template <class R>
  DCA_INLINE R f_r2(R r2) const {
    return R(scale) * (R(amp) * fast_exp(-r2 * R(inv2e0)) - fast_exp(-r2 * R(inv2e)) - R(shift));
  }
  // f from r and r^2 (the pair loop has both); this law needs only r^2.
  template <class R>
  DCA_INLINE R f_of(R /*r*/, R r2) const {
    return f_r2(r2);
  }
};

inline TartakovskyPanchenko::Prepared TartakovskyPanchenko::prepare(double h, double L0,
                                                                    int dim) const {
  Prepared p{*this};
  p.rc = cutoff_over_h * h;
  const double eps = eps_over_cutoff * p.rc, eps0 = eps0_over_eps * eps;
  p.inv2e0 = 1.0 / (2.0 * eps0 * eps0);
  p.inv2e = 1.0 / (2.0 * eps * eps);
  p.amp = A > 0.0 ? A : zero_virial_amplitude(eps0, eps, p.rc, dim);
  p.shift = p.amp * std::exp(-p.rc * p.rc * p.inv2e0) - std::exp(-p.rc * p.rc * p.inv2e);
  p.scale = S / L0;
  return p;
}

}  // namespace dca::core
