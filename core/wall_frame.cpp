#include "core/wall_frame.hpp"

#include <array>
#include <limits>

namespace dca::core {
namespace {

template <int Dim>
struct Box {
  Vec<Dim> lo, hi;
  bool contains(const Vec<Dim>& x) const {
    for (int d = 0; d < Dim; ++d)
      if (x[d] < lo[d] || x[d] > hi[d]) return false;
    return true;
  }
  // Overlap with positive volume (touching faces do not count).
  bool overlaps(const Box& o) const {
    for (int d = 0; d < Dim; ++d)
      if (!(lo[d] < o.hi[d] && o.lo[d] < hi[d])) return false;
    return true;
  }
};

template <int Dim>
Box<Dim> box_of(const Block& b, double L0) {
  Box<Dim> box;
  for (int d = 0; d < Dim; ++d) {
    box.lo[d] = b.origin[d];
    box.hi[d] = b.origin[d] + b.cells[d] * L0;
  }
  return box;
}

struct Face {
  int axis = 0;
  int side = 0;  // -1: the low face, +1: the high face
};

}  // namespace

template <int Dim>
WallFrames<Dim> wall_frames(const std::vector<Block>& blocks, double L0, double reach,
                            const Particles<Dim>& p) {
  std::vector<Box<Dim>> liquid;
  for (const auto& b : blocks)
    if (b.phase == Phase::liquid) liquid.push_back(box_of<Dim>(b, L0));
  // Each solid block's wetted faces.
  std::vector<Box<Dim>> solid;
  std::vector<std::vector<Face>> wetted;
  for (const auto& b : blocks) {
    if (b.phase != Phase::solid) continue;
    const Box<Dim> box = box_of<Dim>(b, L0);
    std::vector<Face> faces;
    for (int d = 0; d < Dim; ++d)
      for (int side : {-1, 1}) {
        Box<Dim> strip = box;
        if (side < 0)
          strip.hi[d] = box.lo[d], strip.lo[d] = box.lo[d] - reach;
        else
          strip.lo[d] = box.hi[d], strip.hi[d] = box.hi[d] + reach;
        for (const auto& l : liquid)
          if (strip.overlaps(l)) {
            faces.push_back({d, side});
            break;
          }
      }
    solid.push_back(box);
    wetted.push_back(faces);
  }
  WallFrames<Dim> f;
  f.normal.assign(p.size(), Vec<Dim>::Zero());
  f.depth.assign(p.size(), 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.phase[i] != Phase::solid) continue;
    const std::uint32_t id = p.id[i];
    for (std::size_t k = 0; k < solid.size(); ++k) {
      if (!solid[k].contains(p.x[i])) continue;
      double best = std::numeric_limits<double>::infinity();
      for (const Face& face : wetted[k]) {
        const double plane = face.side < 0 ? solid[k].lo[face.axis] : solid[k].hi[face.axis];
        const double depth = face.side * (plane - p.x[i][face.axis]);
        if (depth < best) {
          best = depth;
          f.normal[id] = Vec<Dim>::Zero();
          f.normal[id][face.axis] = face.side;
          f.depth[id] = depth;
        }
      }
      break;
    }
  }
  return f;
}

template WallFrames<2> wall_frames<2>(const std::vector<Block>&, double, double,
                                      const Particles<2>&);

}  // namespace dca::core
