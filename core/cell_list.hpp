// Cell-list neighbour search with particles sorted by cell.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <utility>
#include <vector>

#include "core/particles.hpp"

namespace dca::core {

// Cells are radius / k wide (k = cells_per_radius, 1 or 2), so the neighbours of
// a particle lie in the (2k+1)^Dim surrounding cells. build() reorders all
// particle fields by cell; in 2D the 2k+1 cells of one row of that window are
// then one contiguous index range. Half-radius cells (k = 2) cover 6.25 r^2
// around a particle instead of 9 r^2, so fewer of the candidates tested lie
// beyond the radius.
template <int Dim>
class CellList {
 public:
  using V = Vec<Dim>;
  using IVec = Eigen::Matrix<long, Dim, 1>;
  using Range = std::pair<std::uint32_t, std::uint32_t>;
  static constexpr int kMaxK = 2;
  static constexpr int kMaxRanges = Dim == 1 ? 1 : (Dim == 2 ? 2 * kMaxK + 1 : 25);
  using Ranges = std::array<Range, kMaxRanges>;

  // Throws std::length_error when the particle cloud is too spread out for a
  // grid (a particle escaped); callers check the domain before.
  void build(Particles<Dim>& p, double radius, int cells_per_radius = 2) {
    if (cells_per_radius < 1 || cells_per_radius > kMaxK)
      throw std::invalid_argument("cells_per_radius must be 1 or 2");
    radius_ = radius;
    k_ = cells_per_radius;
    // Cells a hair wider than radius / k: floor() of a rounded coordinate can
    // then never put two points closer than the radius k + 1 cells apart.
    inv_cell_ = k_ / (radius * (1.0 + 1e-9));
    const std::size_t n = p.size();
    V lo = V::Constant(0.0), hi = V::Constant(0.0);
    if (n > 0) {
      lo = p.x[0];
      hi = p.x[0];
      for (const auto& xi : p.x) {
        lo = lo.cwiseMin(xi);
        hi = hi.cwiseMax(xi);
      }
    }
    origin_ = lo;
    long total = 1;
    for (int d = 0; d < Dim; ++d) {
      dims_[d] = static_cast<long>(std::floor((hi[d] - lo[d]) * inv_cell_)) + 1;
      total *= dims_[d];
      if (total > static_cast<long>(16 * n + (1 << 20)))
        throw std::length_error("cell grid too large: particles are spread over too wide a domain");
    }
    cell_of_.resize(n);
    for (std::size_t i = 0; i < n; ++i) cell_of_[i] = flat(cell_coord(p.x[i]));
    // Counting sort by cell: stable, so the order is deterministic.
    cell_start_.assign(static_cast<std::size_t>(total) + 1, 0);
    for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell_of_[i] + 1];
    for (long c = 0; c < total; ++c) cell_start_[c + 1] += cell_start_[c];
    order_.resize(n);
    fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      order_[fill_[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
    p.permute(order_);
  }

  double radius() const { return radius_; }
  int cells_per_radius() const { return k_; }
  const V& origin() const { return origin_; }
  long cell_count() const { return static_cast<long>(cell_start_.size()) - 1; }
  // Particles [first, second) lie in cell c.
  Range cell_range(long c) const { return {cell_start_[c], cell_start_[c + 1]}; }

  // The contiguous index ranges (one per row of the window) that hold every
  // particle within the radius of any point of cell c; returns how many.
  // `cells` narrows the window to that many cells either side (at most k).
  int neighbour_ranges(long c, Ranges& out, int cells = kMaxK) const {
    IVec cc;
    for (int d = 0; d < Dim; ++d) {
      cc[d] = c % dims_[d];
      c /= dims_[d];
    }
    return window_ranges(cc, out, std::min(cells, k_));
  }
  // Width of one cell (a hair over radius / k).
  double cell_width() const { return 1.0 / inv_cell_; }

  // Calls f(begin, end) for each contiguous index range that may hold
  // neighbours of a point at xi.
  template <class F>
  void for_each_range(const V& xi, F&& f) const {
    Ranges r;
    const int n = window_ranges(cell_coord(xi), r, k_);
    for (int k = 0; k < n; ++k) f(r[k].first, r[k].second);
  }

  // Calls f(j, r2) for every particle j (including i itself) within the radius.
  template <class F>
  void for_each_neighbour(const Particles<Dim>& p, std::size_t i, F&& f) const {
    const V xi = p.x[i];
    const double r2max = radius_ * radius_;
    for_each_range(xi, [&](std::uint32_t b, std::uint32_t e) {
      for (std::uint32_t j = b; j < e; ++j) {
        const double r2 = (xi - p.x[j]).squaredNorm();
        if (r2 < r2max) f(j, r2);
      }
    });
  }

  std::size_t bytes() const {
    return cell_of_.capacity() * sizeof(long) +
           (cell_start_.capacity() + fill_.capacity() + order_.capacity()) * sizeof(std::uint32_t);
  }

 private:
  int window_ranges(const IVec& c, Ranges& out, int w) const {
    IVec lo, hi;
    for (int d = 0; d < Dim; ++d) {
      lo[d] = std::max<long>(c[d] - w, 0);
      hi[d] = std::min<long>(c[d] + w, dims_[d] - 1);
    }
    int n = 0;
    if constexpr (Dim == 1) {
      out[n++] = {cell_start_[lo[0]], cell_start_[hi[0] + 1]};
    } else if constexpr (Dim == 2) {
      for (long y = lo[1]; y <= hi[1]; ++y) {
        const long row = y * dims_[0];
        out[n++] = {cell_start_[row + lo[0]], cell_start_[row + hi[0] + 1]};
      }
    } else {
      for (long z = lo[2]; z <= hi[2]; ++z)
        for (long y = lo[1]; y <= hi[1]; ++y) {
          const long row = (z * dims_[1] + y) * dims_[0];
          out[n++] = {cell_start_[row + lo[0]], cell_start_[row + hi[0] + 1]};
        }
    }
    return n;
  }
  IVec cell_coord(const V& xi) const {
    IVec c;
    for (int d = 0; d < Dim; ++d)
      c[d] = std::clamp(static_cast<long>(std::floor((xi[d] - origin_[d]) * inv_cell_)), 0L,
                        dims_[d] - 1);
    return c;
  }
  long flat(const IVec& c) const {
    long k = c[Dim - 1];
    for (int d = Dim - 2; d >= 0; --d) k = k * dims_[d] + c[d];
    return k;
  }

  double radius_ = 0.0, inv_cell_ = 0.0;
  int k_ = 2;
  V origin_ = V::Zero();
  IVec dims_ = IVec::Ones();
  std::vector<long> cell_of_;
  std::vector<std::uint32_t> cell_start_, fill_, order_;
};

}  // namespace dca::core
