// Structure-of-arrays particle container: every per-particle field lives here.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/types.hpp"

namespace dca::core {

template <int Dim>
struct Particles {
  using V = Vec<Dim>;

  std::vector<V> x;               // position (m)
  std::vector<V> v;               // velocity (m/s)
  std::vector<V> a;               // acceleration (m/s^2), force scratch
  std::vector<double> m;          // mass (kg per unit depth in 2D)
  std::vector<double> rho;        // summation density (kg/m^Dim)
  std::vector<double> p;          // EOS pressure (Pa)
  std::vector<double> p_vir;      // pair-force virial pressure (Pa): the droplet probe's bulk only
  std::vector<double> ksum;       // kernel sum sum_j (m_j/rho_j) W_ij, filled by probes on demand
  std::vector<Phase> phase;       // liquid or solid
  std::vector<std::uint32_t> id;  // original index, stable across sorts

  std::size_t size() const { return x.size(); }

  // The single list of fields: permute() and resize() go through it, so a new
  // field added here cannot be forgotten by a spatial sort.
  template <class F>
  void for_each_field(F&& f) {
    f(x);
    f(v);
    f(a);
    f(m);
    f(rho);
    f(p);
    f(p_vir);
    f(ksum);
    f(phase);
    f(id);
  }

  void add(const V& pos, const V& vel, double mass, Phase ph) {
    const auto n = static_cast<std::uint32_t>(size());
    x.push_back(pos);
    v.push_back(vel);
    a.push_back(V::Zero());
    m.push_back(mass);
    rho.push_back(0.0);
    p.push_back(0.0);
    p_vir.push_back(0.0);
    ksum.push_back(0.0);
    phase.push_back(ph);
    id.push_back(n);
  }

  // Reorders every field so that new index k holds old index order[k].
  void permute(const std::vector<std::uint32_t>& order) {
    for_each_field([&](auto& field) {
      using Field = std::decay_t<decltype(field)>;
      Field& scratch = scratch_for(field);
      scratch.resize(field.size());
      for (std::size_t k = 0; k < order.size(); ++k) scratch[k] = field[order[k]];
      field.swap(scratch);
    });
  }

  // Capacity down to the size: a field grown by add() holds up to twice its
  // particles (64 % more at 1e4 particles), and permute() hands that buffer on.
  void shrink_to_fit() {
    for_each_field([](auto& field) { field.shrink_to_fit(); });
  }

  std::size_t scratch_bytes() const {
    return s_vec_.capacity() * sizeof(V) + s_dbl_.capacity() * sizeof(double) +
           s_phase_.capacity() * sizeof(Phase) + s_id_.capacity() * sizeof(std::uint32_t);
  }

  std::size_t count(Phase ph) const {
    std::size_t n = 0;
    for (auto q : phase) n += (q == ph);
    return n;
  }

 private:
  // One scratch buffer per field type, reused across sorts so the step loop
  // does not allocate: after the swap it holds the old buffer of the field just
  // permuted, which has the right size for the next field of that type.
  std::vector<V> s_vec_;
  std::vector<double> s_dbl_;
  std::vector<Phase> s_phase_;
  std::vector<std::uint32_t> s_id_;

  std::vector<V>& scratch_for(std::vector<V>&) { return s_vec_; }
  std::vector<double>& scratch_for(std::vector<double>&) { return s_dbl_; }
  std::vector<Phase>& scratch_for(std::vector<Phase>&) { return s_phase_; }
  std::vector<std::uint32_t>& scratch_for(std::vector<std::uint32_t>&) { return s_id_; }
};

}  // namespace dca::core
