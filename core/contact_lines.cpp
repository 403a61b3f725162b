#include "core/contact_lines.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace dca::core {
namespace {

// A region's particle: where it is, the wall it is near.
template <int Dim>
struct NearWall {
  std::uint32_t i;
  Vec<Dim> normal, v_wall;
  int dense = 0;  // liquid neighbours within 2 L0 at or above the region's density
};

int find(std::vector<int>& parent, int k) {
  while (parent[k] != k) k = parent[k] = parent[parent[k]];
  return k;
}

template <int Dim>
Vec<Dim> turn(const Vec<Dim>& n) {
  Vec<Dim> t = Vec<Dim>::Zero();
  t[0] = -n[1], t[1] = n[0];
  return t;
}

// The members within `extent` along the wall of the region's foot: the member
// with the most dense liquid around it (first in index order on a tie), where
// the line meets the meniscus rather than a film's far end.
template <int Dim>
void trim_to_foot(const Particles<Dim>& p, const std::vector<NearWall<Dim>>& near, double extent,
                  std::vector<std::size_t>& g) {
  Vec<Dim> n = Vec<Dim>::Zero();
  std::size_t foot = g.front();
  for (const std::size_t a : g) {
    n += near[a].normal;
    if (near[a].dense > near[foot].dense) foot = a;
  }
  const Vec<Dim> t = turn<Dim>(n.normalized());
  const double s0 = p.x[near[foot].i].dot(t);
  std::erase_if(g, [&](std::size_t a) { return std::abs(p.x[near[a].i].dot(t) - s0) > extent; });
}

}  // namespace

template <int Dim>
void ContactLineTracker<Dim>::update(const Particles<Dim>& p, const CellList<Dim>& cells,
                                     const WallFrames<Dim>& frames, const ContactLineRule& rule,
                                     double t) {
  using W = NearWall<Dim>;
  std::vector<W> near;
  const double near2 = 4.0 * rule.L0 * rule.L0;
  for (std::uint32_t i = 0; i < p.size(); ++i) {
    if (p.phase[i] != Phase::liquid || !(p.rho[i] < rule.rho_max)) continue;
    double best = std::numeric_limits<double>::infinity();
    W w{i, V::Zero(), V::Zero()};
    cells.for_each_neighbour(p, i, [&](std::uint32_t j, double r2) {
      if (p.phase[j] == Phase::liquid && !(p.rho[j] < rule.rho_max) && r2 < near2) ++w.dense;
      if (p.phase[j] != Phase::solid) return;
      const V& n = frames.normal[p.id[j]];
      if (n.squaredNorm() == 0) return;
      const double d = (p.x[i] - p.x[j]).dot(n) - frames.depth[p.id[j]];
      // Ties (a lattice of solids at one depth) keep the first in the cell list's
      // fixed order: deterministic.
      if (d < best) best = d, w.normal = n, w.v_wall = p.v[j];
    });
    if (best < rule.distance) near.push_back(w);
  }
  // Regions closer than 3 L0 are one line (union-find; n is the interface's few).
  std::vector<int> parent(near.size());
  std::iota(parent.begin(), parent.end(), 0);
  const double link2 = 9.0 * rule.L0 * rule.L0;
  for (std::size_t a = 0; a < near.size(); ++a)
    for (std::size_t b = a + 1; b < near.size(); ++b)
      if ((p.x[near[a].i] - p.x[near[b].i]).squaredNorm() < link2 &&
          near[a].normal.dot(near[b].normal) > 0.5)
        parent[find(parent, static_cast<int>(b))] = find(parent, static_cast<int>(a));
  std::vector<int> line_of(near.size(), -1);
  std::vector<std::vector<std::size_t>> groups;  // indices into near, in index order
  for (std::size_t a = 0; a < near.size(); ++a) {
    const int r = find(parent, static_cast<int>(a));
    if (line_of[r] < 0) line_of[r] = static_cast<int>(groups.size()), groups.emplace_back();
    groups[line_of[r]].push_back(a);
  }
  std::vector<Line> found;
  for (auto& g : groups) {
    if (rule.extent > 0) trim_to_foot(p, near, rule.extent, g);
    Line& l = found.emplace_back();
    V wall_velocity = V::Zero(), velocity = V::Zero();  // summed over the members
    for (const std::size_t a : g) {
      l.members.push_back(near[a].i);
      l.centroid += p.x[near[a].i];
      l.normal += near[a].normal;
      wall_velocity += near[a].v_wall;
      velocity += p.v[near[a].i];
    }
    const double n = static_cast<double>(l.members.size());
    l.centroid /= n;
    l.normal.normalize();
    l.tangent = turn<Dim>(l.normal);
    l.v_wall = (wall_velocity / n).dot(l.tangent);
    l.u = (velocity / n).dot(l.tangent) - l.v_wall;
  }
  // Each new line continues the nearest old one on the same wall (within 10 L0).
  const double match2 = 100.0 * rule.L0 * rule.L0;
  std::vector<bool> taken(lines_.size(), false);
  for (auto& l : found) {
    int best = -1;
    double best_d2 = match2;
    for (std::size_t k = 0; k < lines_.size(); ++k) {
      const double d2 = (lines_[k].centroid - l.centroid).squaredNorm();
      if (!taken[k] && d2 < best_d2 && lines_[k].normal.dot(l.normal) > 0.5) best = k, best_d2 = d2;
    }
    if (best >= 0) {
      taken[best] = true;
      l.history = std::move(lines_[best].history);
      l.u_history = std::move(lines_[best].u_history);
    }
    if (!l.history.empty() && l.history.back().first >= t) {  // a re-evaluation
      l.history.pop_back();
      l.u_history.pop_back();
    }
    l.history.emplace_back(t, l.centroid);
    l.u_history.push_back(l.u);
    while (l.history.front().first < t - rule.window) {
      l.history.pop_front();
      l.u_history.pop_front();
    }
    l.u_mean = 0;
    for (const double u : l.u_history) l.u_mean += u;
    l.u_mean /= static_cast<double>(l.u_history.size());
    // Least-squares slope of the position along the tangent; needs a quarter window.
    const std::size_t m = l.history.size();
    if (m >= 3 && l.history.back().first - l.history.front().first >= 0.25 * rule.window) {
      double st = 0, ss = 0;
      for (const auto& [ti, xi] : l.history) st += ti, ss += xi.dot(l.tangent);
      st /= static_cast<double>(m), ss /= static_cast<double>(m);
      double num = 0, den = 0;
      for (const auto& [ti, xi] : l.history) {
        num += (ti - st) * (xi.dot(l.tangent) - ss);
        den += (ti - st) * (ti - st);
      }
      l.v = num / den - l.v_wall;
      l.has_speed = true;
    }
  }
  lines_ = std::move(found);
}

template class ContactLineTracker<2>;

}  // namespace dca::core
