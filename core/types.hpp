// Basic value types shared by the engine.
#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace dca::core {

template <int Dim>
using Vec = Eigen::Matrix<double, Dim, 1>;

// Liquid particles move; solid particles are fixed or prescribed and never
// moved by forces (docs/model.md, pair force: "i is always liquid").
enum class Phase : std::uint8_t { liquid = 0, solid = 1 };
inline constexpr int kPhaseCount = 2;

}  // namespace dca::core
