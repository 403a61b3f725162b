// Cell-list neighbour search with particles sorted by cell.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "core/particles.hpp"

namespace dca::core {

// Cells are at least the search radius wide, so the neighbours of a particle lie
// in the 3^Dim surrounding cells. build() reorders all particle fields by cell;
// in 2D the three cells of one row are then one contiguous index range, so a
// particle visits 3 ranges (9 in 3D).
template <int Dim>
class CellList {
 public:
  using V = Vec<Dim>;
  using IVec = Eigen::Matrix<long, Dim, 1>;

  // Throws std::length_error when the particle cloud is too spread out for a
  // grid (a particle escaped); callers check the domain before.
  void build(Particles<Dim>& p, double radius) {
    radius_ = radius;
    // Cells a hair wider than the radius: floor() of a rounded coordinate can
    // then never put two points closer than the radius two cells apart.
    inv_cell_ = 1.0 / (radius * (1.0 + 1e-9));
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

  // Calls f(begin, end) for each contiguous index range that may hold
  // neighbours of a point at xi.
  template <class F>
  void for_each_range(const V& xi, F&& f) const {
    const IVec c = cell_coord_clamped(xi);
    IVec lo, hi;
    for (int d = 0; d < Dim; ++d) {
      lo[d] = std::max<long>(c[d] - 1, 0);
      hi[d] = std::min<long>(c[d] + 1, dims_[d] - 1);
    }
    if constexpr (Dim == 1) {
      f(cell_start_[lo[0]], cell_start_[hi[0] + 1]);
    } else if constexpr (Dim == 2) {
      for (long y = lo[1]; y <= hi[1]; ++y) {
        const long row = y * dims_[0];
        f(cell_start_[row + lo[0]], cell_start_[row + hi[0] + 1]);
      }
    } else {
      for (long z = lo[2]; z <= hi[2]; ++z)
        for (long y = lo[1]; y <= hi[1]; ++y) {
          const long row = (z * dims_[1] + y) * dims_[0];
          f(cell_start_[row + lo[0]], cell_start_[row + hi[0] + 1]);
        }
    }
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

 private:
  IVec cell_coord(const V& xi) const {
    IVec c;
    for (int d = 0; d < Dim; ++d)
      c[d] = std::clamp(static_cast<long>(std::floor((xi[d] - origin_[d]) * inv_cell_)), 0L,
                        dims_[d] - 1);
    return c;
  }
  IVec cell_coord_clamped(const V& xi) const { return cell_coord(xi); }
  long flat(const IVec& c) const {
    long k = c[Dim - 1];
    for (int d = Dim - 2; d >= 0; --d) k = k * dims_[d] + c[d];
    return k;
  }

  double radius_ = 0.0, inv_cell_ = 0.0;
  V origin_ = V::Zero();
  IVec dims_ = IVec::Ones();
  std::vector<long> cell_of_;
  std::vector<std::uint32_t> cell_start_, fill_, order_;
};

}  // namespace dca::core
