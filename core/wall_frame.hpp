// The wall frame of each solid particle: the outward unit normal of the wall
// surface it belongs to and its depth below that surface, from the scene's
// blocks. A wall model that continues the liquid's velocity profile into the
// wall (laminar_viscosity with wall = navier, docs/model.md "Walls and slip")
// needs both: the distance of a liquid particle from the surface is then
// x_ij . n_j - depth_j for any of its solid neighbours j.
//
// The surface of a solid block is its faces that liquid can reach: a face is
// wetted where a liquid block overlaps the strip of width `reach` beyond it
// (the tube's inner wall faces and bottom top face, a substrate's top face,
// a channel wall's face towards the gap; not the outer faces). A solid particle
// takes the nearest wetted face of its block; a block with none leaves its
// particles without a frame (normal 0), and the wall model then treats their
// pairs as plain ones. The faces are those of the block as placed at the start:
// blocks move rigidly, so normals and depths do not change.
#pragma once

#include <vector>

#include "core/particles.hpp"
#include "core/scene.hpp"

namespace dca::core {

template <int Dim>
struct WallFrames {
  std::vector<Vec<Dim>> normal;  // by particle id; zero for liquid and frameless solids
  std::vector<double> depth;     // by particle id (m), >= 0
};

// blocks as placed (after a receding substrate's shift); p in creation order.
template <int Dim>
WallFrames<Dim> wall_frames(const std::vector<Block>& blocks, double L0, double reach,
                            const Particles<Dim>& p);

}  // namespace dca::core
