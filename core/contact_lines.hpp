// Contact lines found in the particles and followed in time: what the
// contact-line friction (core/forces/contact_line_friction.hpp) acts on. A
// contact-line region is the liquid within a distance of a wall surface (the
// wall frames' normals and depths) whose summation density is below a
// threshold (its kernel reaches past the free surface); regions closer than
// 3 L0 are one contact line. Each line's speed along its wall, relative to the
// wall, is the least-squares slope of its centroid's position over a window.
// 2D: the wall tangent is the normal turned by +90 degrees.
#pragma once

#include <cstdint>
#include <deque>
#include <vector>

#include "core/cell_list.hpp"
#include "core/particles.hpp"
#include "core/wall_frame.hpp"

namespace dca::core {

struct ContactLineRule {
  double rho_max = 0;   // density below which near-wall liquid is in a region (kg/m^Dim)
  double distance = 0;  // how close to a wall surface (m)
  double window = 0;    // speed: least squares over this long (s)
  double L0 = 0;
  // Keep only the members within this distance along the wall of the one with
  // the most dense liquid around it (the line's foot at the meniscus), so that
  // a film left on the wall is not part of the line; 0 keeps the whole region.
  double extent = 0;
};

template <int Dim>
class ContactLineTracker {
 public:
  using V = Vec<Dim>;
  struct Line {
    V centroid = V::Zero(), normal = V::Zero(), tangent = V::Zero();
    double v_wall = 0;       // the wall's own speed along the tangent
    double v = 0;            // the contact line's speed along the tangent, relative to the wall
    bool has_speed = false;  // enough history for a slope
    // The members' own mean speed along the tangent relative to the wall, now
    // and averaged over the same window as v: v - u_mean is the part of the
    // line's motion that is not the members' sliding (rolling, membership).
    double u = 0, u_mean = 0;
    std::vector<std::uint32_t> members;        // indices into the particles (this state's order)
    std::deque<std::pair<double, V>> history;  // (t, centroid)
    std::deque<double> u_history;              // u at the same times
  };

  // Finds this state's contact lines (positions at time t), matches them to the
  // previous ones and updates their speeds. Deterministic: members in index order.
  void update(const Particles<Dim>& p, const CellList<Dim>& cells, const WallFrames<Dim>& frames,
              const ContactLineRule& rule, double t);
  const std::vector<Line>& lines() const { return lines_; }

 private:
  std::vector<Line> lines_;
};

}  // namespace dca::core
