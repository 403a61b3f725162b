// Solid blocks: building the particles (with the substrate's motion applied),
// starting a block's motion, when a run ends, and the state checks (NaN,
// escaped domain, penetration of a solid).
#include <cmath>
#include <cstdint>
#include <string>

#include "core/errors.hpp"
#include "core/simulation.hpp"
#include "core/wall_frame.hpp"

namespace dca::core {
namespace {
// A number in [-1, 1) from (seed, particle, axis): splitmix64 (Steele, Lea &
// Flood 2014), so the perturbation does not depend on thread count or order.
double jitter_unit(int seed, std::size_t particle, int axis) {
  // Multiplying by an odd constant keeps every seed's pattern distinct.
  std::uint64_t z =
      static_cast<std::uint64_t>(seed) * 0xd1b54a32d192ed03ULL ^ (particle * 4 + axis);
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-52 - 1.0;
}
}  // namespace

template <int Dim>
void Simulation<Dim>::build_particles() {
  const double L0 = scene_.resolution.L0;
  const double range = std::visit([](const auto& l) { return l.range(); }, law_);
  std::vector<Block> blocks = scene_.blocks;
  if (const auto& sub = scene_.substrate) {
    const auto k = static_cast<std::size_t>(sub->block);
    if (k >= blocks.size() || blocks[k].phase != Phase::solid)
      throw SceneError("/substrate/block", "must index a solid block of /geometry/blocks");
    blocks[k].velocity = {0, sub->sign() * sub->speed, 0};
    blocks[k].start_time = sub->settle;
    blocks[k].ramp = sub->ramp;
    if (sub->direction == Direction::receding) {
      blocks[k].origin[1] += sub->travel;
      for (auto& b : blocks)
        if (b.phase == Phase::liquid) b.origin[1] += sub->travel;
    }
  }
  const double mass = scene_.material.rho0 * std::pow(L0, Dim);
  for (const auto& b : blocks) {
    std::array<int, 3> n = b.cells;
    for (int d = Dim; d < 3; ++d) n[d] = 1;
    V vel;
    for (int d = 0; d < Dim; ++d) vel[d] = b.velocity[d];
    SolidRegion reg;
    if (b.phase == Phase::solid) {
      for (int d = 0; d < Dim; ++d) {
        reg.lo[d] = b.origin[d];
        reg.hi[d] = b.origin[d] + b.cells[d] * L0;
      }
      reg.v = vel;
      reg.offset = V::Zero();
      reg.start = b.start_time;
      reg.ramp = b.ramp;
      reg.moving = b.start_time <= 0 && b.ramp <= 0;
      reg.factor = reg.moving ? 1.0 : 0.0;
      reg.id_begin = static_cast<std::uint32_t>(p_.size());
      // A wall thinner than the pair force's range truncates the adhesion a
      // liquid particle next to it feels (docs/model.md): legal, but worth a warning.
      int thin = b.cells[0];
      for (int d = 1; d < Dim; ++d) thin = std::min(thin, b.cells[d]);
      if (thin * L0 < range * (1 - 1e-9))
        warnings_.push_back("a solid block is " + std::to_string(thin) +
                            " layers thick, thinner than the pair force's range (" +
                            std::to_string(range / L0) + " L0): adhesion is truncated");
    }
    const V v0 = (b.phase == Phase::solid && !reg.moving) ? V::Zero() : vel;
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i) {
          const int idx[3] = {i, j, k};
          V x;
          for (int d = 0; d < Dim; ++d) x[d] = b.origin[d] + (idx[d] + 0.5) * L0;
          if (b.phase == Phase::liquid && scene_.jitter > 0)
            for (int d = 0; d < Dim; ++d)
              x[d] += scene_.jitter * L0 * jitter_unit(scene_.seed, p_.size(), d);
          p_.add(x, v0, mass, b.phase);
        }
    if (b.phase == Phase::solid) {
      reg.id_end = static_cast<std::uint32_t>(p_.size());
      solids_.push_back(reg);
    }
  }
  if (p_.size() == 0) throw SceneError("/geometry/blocks", "the scene has no particles");
  bool frames = false;
  for_each_form(forces_,
                [&](const auto& f) { frames |= needs_wall_frame<std::decay_t<decltype(f)>>(); });
  frames |= scene_.forces.contact_line_friction.has_value();  // the region's wall distance
  if (frames) wall_frames_ = dca::core::wall_frames<Dim>(blocks, L0, search_radius_, p_);
}

// A solid block with a start time rests until then; from the step that reaches
// it on, its particles carry the block's velocity, reached linearly over the ramp.
template <int Dim>
void Simulation<Dim>::start_solid_motion() {
  for (auto& reg : solids_) {
    if (reg.moving || t_ + 1e-15 < reg.start) continue;
    const double f = reg.ramp > 0 ? std::min(1.0, (t_ - reg.start) / reg.ramp) : 1.0;
    if (f == reg.factor) continue;
    reg.factor = f;
    reg.moving = f >= 1.0;
    for (std::size_t i = 0; i < p_.size(); ++i)
      if (p_.id[i] >= reg.id_begin && p_.id[i] < reg.id_end) p_.v[i] = f * reg.v;
  }
}

template <int Dim>
double Simulation<Dim>::t_end() const {
  double t = scene_.time.t_max;
  if (scene_.substrate) t = std::min(t, scene_.substrate->end_time());
  return t;
}

template <int Dim>
bool Simulation<Dim>::check_state(Termination& why, std::string& detail) {
  double vmax2 = 0, amax2 = 0;
  bool finite = true, inside = true;
  const long n = static_cast<long>(p_.size());
  for (long i = 0; i < n; ++i) {
    const double v2 = p_.v[i].squaredNorm(), a2 = p_.a[i].squaredNorm();
    if (!std::isfinite(v2) || !std::isfinite(a2) || !p_.x[i].allFinite()) finite = false;
    vmax2 = std::max(vmax2, v2);
    amax2 = std::max(amax2, a2);
    for (int d = 0; d < Dim; ++d)
      if (p_.x[i][d] < domain_lo_[d] || p_.x[i][d] > domain_hi_[d]) inside = false;
  }
  v_max_ = std::sqrt(vmax2);
  a_max_ = std::sqrt(amax2);
  if (!finite) {
    why = Termination::unstable_nan;
    detail = "non-finite position, velocity or acceleration at " + state_text();
    return false;
  }
  if (!inside) {
    why = Termination::escaped_domain;
    detail = "a particle left the domain (geometry/domain_margin) at " + state_text();
    return false;
  }
  // Penetration: a liquid particle inside the extent of a solid block (its
  // particles' cells), which moves with the block's prescribed velocity.
  for (const auto& reg : solids_) {
    const V shift = reg.offset;
    for (long i = 0; i < n; ++i) {
      if (p_.phase[i] != Phase::liquid) continue;
      bool in = true;
      for (int d = 0; d < Dim && in; ++d)
        in = p_.x[i][d] > reg.lo[d] + shift[d] && p_.x[i][d] < reg.hi[d] + shift[d];
      if (in) {
        why = Termination::penetration;
        detail =
            "liquid particle " + std::to_string(p_.id[i]) + " entered a solid at " + state_text();
        return false;
      }
    }
  }
  return true;
}

template void Simulation<2>::build_particles();
template void Simulation<2>::start_solid_motion();
template double Simulation<2>::t_end() const;
template bool Simulation<2>::check_state(Termination&, std::string&);

}  // namespace dca::core
