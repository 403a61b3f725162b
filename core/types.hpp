// Basic value types shared by the engine.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "core/options.hpp"

namespace dca::core {

template <int Dim>
using Vec = Eigen::Matrix<double, Dim, 1>;

// Liquid particles move; solid particles are fixed or prescribed and never
// moved by forces (docs/model.md, pair force: "i is always liquid").
enum class Phase : std::uint8_t { liquid = 0, solid = 1 };
inline constexpr int kPhaseCount = 2;
inline constexpr EnumOption<Phase, 2> kPhaseOption{
    "geometry.blocks[].phase",
    "phase",
    "what a block's particles are",
    {{{"liquid", Phase::liquid, "moved by the forces"},
      {"solid", Phase::solid, "wall: fixed, or moved at a prescribed velocity"}}}};

}  // namespace dca::core
