// The particle fields the pair loops read, one flat array per component in the
// loop's precision (double, or float where a scene asks for it), refreshed from
// Particles after each neighbour sort. Flat arrays let a loop over a neighbour
// range vectorise; per-particle terms (P/rho^2, the wall pressure) are computed
// here once instead of once per pair.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/particles.hpp"

namespace dca::core {

// The pair loops' working arrays (core/pair_loops_impl.hpp): the reactions
// each pair adds to its other particle, and which cells have a solid within
// reach. Kept between steps, so that a step does not allocate, and counted in
// PackedParticles::bytes().
template <int Dim, class Real>
struct PairScratch {
  std::array<std::vector<Real>, Dim> react;  // the force loop's reactions
  std::vector<Real> rho_react;               // the density loop's
  std::vector<char> near;                    // per cell of CellList::colour_cells
  std::size_t bytes() const {
    std::size_t b = rho_react.capacity() * sizeof(Real) + near.capacity();
    for (const auto& a : react) b += a.capacity() * sizeof(Real);
    return b;
  }
};

template <int Dim, class Real>
struct PackedParticles {
  std::array<std::vector<Real>, Dim> x, v;  // x relative to `origin`
  std::vector<Real> m, rho, pr, pw, solid;  // pr = P/rho^2; pw = 2 max(P,0)/rho^2; solid: 0 or 1
  std::vector<Real> inv_m;                  // 1/m (0 where m = 0): a pair's reaction m_i/m_j
  // solids_before[i]: solids among particles [0, i), so that a neighbour range
  // [b, e) holds solids_before[e] - solids_before[b] of them.
  std::vector<std::uint32_t> solids_before;
  // Wall normal and depth of each solid (core/wall_frame.hpp), packed only for
  // a scene whose wall model needs them (pack_wall_frame); else empty.
  std::array<std::vector<Real>, Dim> wn;
  std::vector<Real> wd;
  Vec<Dim> origin = Vec<Dim>::Zero();
  PairScratch<Dim, Real> scratch;  // written by the pair loops
  bool solids_in(std::uint32_t b, std::uint32_t e) const {
    return solids_before[e] != solids_before[b];
  }

  // The pair loops round each neighbour range up to whole vectors and mask the
  // lanes past its end, so they may read up to kPad entries past the last
  // particle: the arrays carry that many inert entries (far away, massless).
  static constexpr std::size_t kPad = 16;
  void resize(std::size_t n) {
    const std::size_t np = n + kPad;
    for (int d = 0; d < Dim; ++d) x[d].assign(np, Real(1e15)), v[d].assign(np, Real(0));
    m.assign(np, Real(0)), inv_m.assign(np, Real(0)), rho.assign(np, Real(1)),
        pr.assign(np, Real(0));
    pw.assign(np, Real(0)), solid.assign(np, Real(0));
  }
  // Positions, velocities, masses and phases: after every sort and drift.
  void pack_kinematics(const Particles<Dim>& p, const Vec<Dim>& o) {
    origin = o;
    const std::size_t n = p.size();
    if (m.size() != n + kPad) resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      for (int d = 0; d < Dim; ++d) {
        x[d][i] = static_cast<Real>(p.x[i][d] - o[d]);
        v[d][i] = static_cast<Real>(p.v[i][d]);
      }
      m[i] = static_cast<Real>(p.m[i]);
      inv_m[i] = m[i] != Real(0) ? Real(1) / m[i] : Real(0);
      solid[i] = p.phase[i] == Phase::solid ? Real(1) : Real(0);
    }
    solids_before.resize(n + 1);
    solids_before[0] = 0;
    for (std::size_t i = 0; i < n; ++i)
      solids_before[i + 1] = solids_before[i] + (p.phase[i] == Phase::solid);
  }
  // By particle id (normal, depth): after every sort.
  template <class Frames>
  void pack_wall_frame(const Particles<Dim>& p, const Frames& f) {
    const std::size_t n = p.size();
    for (int d = 0; d < Dim; ++d) wn[d].assign(n + kPad, Real(0));
    wd.assign(n + kPad, Real(0));
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t id = p.id[i];
      for (int d = 0; d < Dim; ++d) wn[d][i] = static_cast<Real>(f.normal[id][d]);
      wd[i] = static_cast<Real>(f.depth[id]);
    }
  }
  // Density and pressure terms: after the density and the EOS.
  void pack_pressure(const Particles<Dim>& p) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double r = p.rho[i], inv = 1.0 / (r * r);
      rho[i] = static_cast<Real>(r);
      pr[i] = static_cast<Real>(p.p[i] * inv);
      pw[i] = static_cast<Real>(2.0 * (p.p[i] > 0.0 ? p.p[i] : 0.0) * inv);
    }
  }
  std::size_t bytes() const {
    std::size_t b = 0;
    for (int d = 0; d < Dim; ++d) b += (x[d].capacity() + v[d].capacity()) * sizeof(Real);
    b += (m.capacity() + inv_m.capacity() + rho.capacity() + pr.capacity() + pw.capacity() +
          solid.capacity()) *
         sizeof(Real);
    return b + solids_before.capacity() * sizeof(std::uint32_t) + scratch.bytes();
  }
};

}  // namespace dca::core
