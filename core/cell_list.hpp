// Cell-list neighbour search with particles sorted by cell.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <tuple>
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
//
// Periodic along x (set_periodic_x): the grid's x cells tile the period
// exactly (a whole number of cells, each at least radius / k wide), and a window
// that runs past either end wraps around. The wrapped part is its own range
// whose particles are seen at their image x + shift (shift = -+ period): a pair
// loop compares x_i - shift with x_j. Positions must lie in [lo, lo + period).
template <int Dim>
class CellList {
 public:
  using V = Vec<Dim>;
  using IVec = Eigen::Matrix<long, Dim, 1>;
  // Particles [first, second), seen at x + shift along x (0 unless wrapped),
  // sorted by x; they lie within [lo[k], hi[k]] along axis k + 1 (the row's
  // cells; infinite at the grid's edges). `side` orders the window's rows so
  // that a pair loop may take each pair once (from one of its two particles):
  // kAhead for the rows after the cell's own (and the wrapped part to its
  // right), kOwnRow for the own row's unwrapped range (the pairs j > i),
  // kBehind for the others.
  enum Side : int { kBehind = -1, kOwnRow = 0, kAhead = 1 };
  struct Range {
    std::uint32_t first = 0, second = 0;
    double shift = 0.0;
    std::array<double, 2> lo{}, hi{};
    Side side = kOwnRow;
  };
  static constexpr int kMaxK = 2;
  // A periodic window splits each row in two.
  static constexpr int kMaxRanges = 2 * (Dim == 1 ? 1 : (Dim == 2 ? 2 * kMaxK + 1 : 25));
  using Ranges = std::array<Range, kMaxRanges>;

  // Periodic along x over [lo, hi); the next build() applies it.
  void set_periodic_x(double lo, double hi) {
    periodic_ = true;
    x_lo_ = lo;
    period_ = hi - lo;
  }
  bool periodic() const { return periodic_; }
  double period() const { return period_; }
  // Fewest cells the period must hold so that a window never meets a cell twice.
  static int min_periodic_cells(int cells_per_radius) { return 2 * cells_per_radius + 1; }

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
    inv_cell_axis_ = V::Constant(inv_cell_);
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
    if (periodic_) {
      // Whole cells over the period, none narrower than radius / k.
      const long nx = static_cast<long>(std::floor(period_ * inv_cell_));
      if (nx < min_periodic_cells(k_))
        throw std::invalid_argument("periodic x: the period holds fewer than 2k+1 cells");
      origin_[0] = x_lo_;
      inv_cell_axis_[0] = static_cast<double>(nx) / period_;
    }
    long total = 1;
    for (int d = 0; d < Dim; ++d) {
      dims_[d] = (periodic_ && d == 0)
                     ? static_cast<long>(std::floor(period_ * inv_cell_axis_[0] + 0.5))
                     : static_cast<long>(std::floor((hi[d] - lo[d]) * inv_cell_)) + 1;
      total *= dims_[d];
      if (total > static_cast<long>(16 * n + (1 << 20)))
        throw std::length_error("cell grid too large: particles are spread over too wide a domain");
    }
    if (total > static_cast<long>(std::numeric_limits<std::uint32_t>::max()))
      throw std::length_error("cell grid too large for 32-bit cell indices");
    cell_of_.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      cell_of_[i] = static_cast<std::uint32_t>(flat(cell_coord(p.x[i])));
    // Counting sort by cell: stable, so the order is deterministic.
    cell_start_.assign(static_cast<std::size_t>(total) + 1, 0);
    for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell_of_[i] + 1];
    for (long c = 0; c < total; ++c) cell_start_[c + 1] += cell_start_[c];
    order_.resize(n);
    fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      order_[fill_[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
    // Within a cell by x (ties by index): a row of cells is then sorted by x,
    // and a pair loop takes a particle's candidates from it as one sub-range
    // (RowWindows, core/pair_loops_impl.hpp). The last build's order is nearly
    // sorted, so insertion sort is about linear.
    for (long c = 0; c < total; ++c)
      insertion_sort(order_.data() + cell_start_[c], order_.data() + cell_start_[c + 1], p);
    p.permute(order_);
    sort_by_colour();
  }

  double radius() const { return radius_; }
  int cells_per_radius() const { return k_; }
  const V& origin() const { return origin_; }
  long cell_count() const { return static_cast<long>(cell_start_.size()) - 1; }
  // Particles [first, second) lie in cell c.
  std::pair<std::uint32_t, std::uint32_t> cell_range(long c) const {
    return {cell_start_[c], cell_start_[c + 1]};
  }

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
  // The extent of cell c along axis d (unbounded at the grid's edges).
  std::pair<double, double> cell_extent(long c, int d) const {
    for (int k = 0; k < d; ++k) c /= dims_[k];
    return band(d, c % dims_[d]);
  }
  // Width of one cell (a hair over radius / k).
  double cell_width() const { return 1.0 / inv_cell_; }

  // The non-empty cells in the order the pair loops run them: by colour, then
  // by tile, then ascending. A tile is a block of cells; a cell writes
  // (through the pairs a loop takes from it once, Range::side) only to the
  // particles of its own cell and of the cells ahead within its window, so a
  // tile writes within its own cells and a margin of k cells (ahead only
  // along the last axis). Tiles at least 2k cells wide (k along the last
  // axis), coloured by the parity of their index along each axis, never share
  // a written particle with another tile of their colour: the tiles of a
  // colour run on any threads at once, each tile's cells in order on one, and
  // the order in which a particle receives its pairs' terms does not depend
  // on the thread count. The tiles' size depends on the grid alone (about 16
  // per axis, 2k to 32 cells wide): large enough that a tile's particles stay
  // in cache while it runs. Tiles of colour k are colour_tile(k) ..
  // colour_tile(k + 1) - 1; tile u holds colour_cells()[tile_start(u) ..
  // tile_start(u + 1)).
  int colour_count() const { return static_cast<int>(colour_tile_.size()) - 1; }
  std::size_t colour_tile(int k) const { return colour_tile_[k]; }
  std::size_t tile_start(std::size_t u) const { return tile_start_[u]; }
  const std::vector<long>& colour_cells() const { return colour_cells_; }

  // Calls f(begin, end, xs) for each contiguous index range that may hold
  // neighbours of a point at xi; xs is xi seen from that range (xi - shift), so
  // that xs - x_j is the pair's separation.
  template <class F>
  void for_each_range(const V& xi, F&& f) const {
    Ranges r;
    const int n = window_ranges(cell_coord(xi), r, k_);
    for (int k = 0; k < n; ++k) {
      V xs = xi;
      xs[0] -= r[k].shift;
      f(r[k].first, r[k].second, xs);
    }
  }
  // x wrapped into the period (unchanged where not periodic).
  double wrap_x(double x) const {
    if (!periodic_) return x;
    return x - period_ * std::floor((x - x_lo_) / period_);
  }

  // Calls f(j, r2) for every particle j (including i itself) within the radius.
  template <class F>
  void for_each_neighbour(const Particles<Dim>& p, std::size_t i, F&& f) const {
    const double r2max = radius_ * radius_;
    for_each_range(p.x[i], [&](std::uint32_t b, std::uint32_t e, const V& xs) {
      for (std::uint32_t j = b; j < e; ++j) {
        const double r2 = (xs - p.x[j]).squaredNorm();
        if (r2 < r2max) f(j, r2);
      }
    });
  }

  std::size_t bytes() const {
    return cell_of_.capacity() * sizeof(std::uint32_t) +
           (cell_start_.capacity() + fill_.capacity() + order_.capacity()) * sizeof(std::uint32_t) +
           (grid_cells_.capacity() + grid_tile_start_.capacity()) * sizeof(std::uint32_t) +
           colour_cells_.capacity() * sizeof(long) +
           (grid_colour_tile_.capacity() + colour_tile_.capacity() + tile_start_.capacity()) *
               sizeof(std::size_t);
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
      out[n++] = {cell_start_[lo[0]], cell_start_[hi[0] + 1], 0.0, {}, {}, kOwnRow};
    } else if constexpr (Dim == 2) {
      // Periodic x: the cells past an end are those at the other end, at the image
      // shift -period (left of the grid) or +period (right of it).
      long x0 = lo[0], x1 = hi[0];
      bool wrap_left = false, wrap_right = false;
      if (periodic_) {
        x0 = c[0] - w, x1 = c[0] + w;
        wrap_left = x0<0, wrap_right = x1> dims_[0] - 1;
        x0 = std::max<long>(x0, 0), x1 = std::min<long>(x1, dims_[0] - 1);
      }
      for (long y = lo[1]; y <= hi[1]; ++y) {
        const long row = y * dims_[0];
        const auto [ylo, yhi] = band(1, y);
        const Side side = y > c[1] ? kAhead : (y < c[1] ? kBehind : kOwnRow);
        out[n++] = {
            cell_start_[row + x0], cell_start_[row + x1 + 1], 0.0, {ylo, 0}, {yhi, 0}, side};
        if (wrap_left)
          out[n++] = {cell_start_[row + dims_[0] + (c[0] - w)],
                      cell_start_[row + dims_[0]],
                      -period_,
                      {ylo, 0},
                      {yhi, 0},
                      side == kOwnRow ? kBehind : side};
        if (wrap_right)
          out[n++] = {cell_start_[row], cell_start_[row + (c[0] + w - dims_[0]) + 1],
                      period_,          {ylo, 0},
                      {yhi, 0},         side == kOwnRow ? kAhead : side};
      }
    } else {
      for (long z = lo[2]; z <= hi[2]; ++z)
        for (long y = lo[1]; y <= hi[1]; ++y) {
          const long row = (z * dims_[1] + y) * dims_[0];
          const auto [ylo, yhi] = band(1, y);
          const auto [zlo, zhi] = band(2, z);
          const Side side = (z > c[2] || (z == c[2] && y > c[1])) ? kAhead
                            : (z == c[2] && y == c[1])            ? kOwnRow
                                                                  : kBehind;
          out[n++] = {cell_start_[row + lo[0]],
                      cell_start_[row + hi[0] + 1],
                      0.0,
                      {ylo, zlo},
                      {yhi, zhi},
                      side};
        }
    }
    return n;
  }
  // Tiles along axis d: their width (at least the margin a tile writes beyond
  // itself on its far side, so that tiles two apart never meet) and count.
  // Along a periodic x the last tile takes the remainder (a narrower one
  // would let its neighbours' margins meet across the wrap), and with an odd
  // count it takes a third class (it meets the first tile across the wrap).
  struct TileAxis {
    long width = 1, count = 1;
    int classes = 1;
    bool odd_wrap = false;
  };
  TileAxis tile_axis(int d) const {
    TileAxis a;
    const long least = d == Dim - 1 ? k_ : 2 * k_;
    a.width = std::clamp<long>(dims_[d] / 16, least, std::max<long>(least, 32));
    const bool wrap = periodic_ && d == 0 && Dim > 1;
    a.count = wrap ? std::max<long>(1, dims_[d] / a.width) : (dims_[d] + a.width - 1) / a.width;
    a.odd_wrap = wrap && a.count > 1 && a.count % 2 == 1;
    a.classes = a.count == 1 ? 1 : (a.odd_wrap ? 3 : 2);
    return a;
  }
  // Every cell in (colour, tile, cell) order, with each tile's start and
  // each colour's first tile: they depend on the grid's shape alone, so they
  // are made again only when it changes.
  void tile_grid() {
    std::array<TileAxis, Dim> axes;
    int ncolour = 1;
    for (int d = 0; d < Dim; ++d) axes[d] = tile_axis(d), ncolour *= axes[d].classes;
    struct Key {
      int colour;
      long tile, cell;
      bool operator<(const Key& o) const {
        return std::tie(colour, tile, cell) < std::tie(o.colour, o.tile, o.cell);
      }
    };
    std::vector<Key> keys;
    keys.reserve(static_cast<std::size_t>(cell_count()));
    for (long c = 0; c < cell_count(); ++c) {
      long rest = c, tile = 0, tile_base = 1;
      int colour = 0, colour_base = 1;
      for (int d = 0; d < Dim; ++d) {
        const long x = rest % dims_[d];
        rest /= dims_[d];
        const long t = std::min(x / axes[d].width, axes[d].count - 1);
        const int cls = axes[d].odd_wrap && t == axes[d].count - 1 ? 2 : static_cast<int>(t % 2);
        tile += t * tile_base, tile_base *= axes[d].count;
        colour += cls * colour_base, colour_base *= axes[d].classes;
      }
      keys.push_back({colour, tile, c});
    }
    std::sort(keys.begin(), keys.end());
    grid_cells_.resize(keys.size());
    grid_tile_start_.clear();
    grid_colour_tile_.assign(static_cast<std::size_t>(ncolour) + 1, 0);
    for (std::size_t t = 0; t < keys.size(); ++t) {
      grid_cells_[t] = static_cast<std::uint32_t>(keys[t].cell);
      if (t == 0 || keys[t].tile != keys[t - 1].tile) {
        grid_tile_start_.push_back(static_cast<std::uint32_t>(t));
        ++grid_colour_tile_[keys[t].colour + 1];
      }
    }
    grid_tile_start_.push_back(static_cast<std::uint32_t>(keys.size()));
    for (int k = 0; k < ncolour; ++k) grid_colour_tile_[k + 1] += grid_colour_tile_[k];
    tiled_dims_ = dims_, tiled_k_ = k_, tiled_periodic_ = periodic_;
  }
  // The non-empty cells in the grid's tile order, and the offsets of the
  // tiles that hold any.
  void sort_by_colour() {
    if (grid_cells_.size() != static_cast<std::size_t>(cell_count()) || tiled_dims_ != dims_ ||
        tiled_k_ != k_ || tiled_periodic_ != periodic_)
      tile_grid();
    const int ncolour = static_cast<int>(grid_colour_tile_.size()) - 1;
    colour_cells_.clear();
    tile_start_.clear();
    colour_tile_.assign(static_cast<std::size_t>(ncolour) + 1, 0);
    for (int k = 0; k < ncolour; ++k)
      for (std::size_t u = grid_colour_tile_[k]; u < grid_colour_tile_[k + 1]; ++u) {
        const std::size_t first = colour_cells_.size();
        for (std::uint32_t t = grid_tile_start_[u]; t < grid_tile_start_[u + 1]; ++t) {
          const std::uint32_t c = grid_cells_[t];
          if (cell_start_[c] != cell_start_[c + 1]) colour_cells_.push_back(c);
        }
        if (colour_cells_.size() == first) continue;
        tile_start_.push_back(first);
        ++colour_tile_[k + 1];
      }
    tile_start_.push_back(colour_cells_.size());
    for (int k = 0; k < ncolour; ++k) colour_tile_[k + 1] += colour_tile_[k];
  }

  // The extent of cell index k along axis d, unbounded past the grid's first
  // and last cells (whatever the rounding of a coordinate at the edge).
  std::pair<double, double> band(int d, long k) const {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    const double w = 1.0 / inv_cell_axis_[d];
    return {k == 0 ? -kInf : origin_[d] + static_cast<double>(k) * w,
            k == dims_[d] - 1 ? kInf : origin_[d] + static_cast<double>(k + 1) * w};
  }
  static void insertion_sort(std::uint32_t* b, std::uint32_t* e, const Particles<Dim>& p) {
    const auto before = [&](std::uint32_t a, std::uint32_t c) {
      return p.x[a][0] < p.x[c][0] || (p.x[a][0] == p.x[c][0] && a < c);
    };
    for (std::uint32_t* i = b + (b != e); i < e; ++i) {
      const std::uint32_t v = *i;
      std::uint32_t* j = i;
      for (; j > b && before(v, j[-1]); --j) *j = j[-1];
      *j = v;
    }
  }
  IVec cell_coord(const V& xi) const {
    IVec c;
    for (int d = 0; d < Dim; ++d)
      c[d] = std::clamp(static_cast<long>(std::floor((xi[d] - origin_[d]) * inv_cell_axis_[d])), 0L,
                        dims_[d] - 1);
    return c;
  }
  long flat(const IVec& c) const {
    long k = c[Dim - 1];
    for (int d = Dim - 2; d >= 0; --d) k = k * dims_[d] + c[d];
    return k;
  }

  double radius_ = 0.0, inv_cell_ = 0.0;
  V inv_cell_axis_ = V::Zero();  // inv_cell_, but the period's own along a periodic x
  bool periodic_ = false;
  double x_lo_ = 0.0, period_ = 0.0;
  int k_ = 2;
  V origin_ = V::Zero();
  IVec dims_ = IVec::Ones();
  std::vector<std::uint32_t> cell_of_;
  std::vector<std::uint32_t> cell_start_, fill_, order_;
  // The grid's tile order (tile_grid) and this build's non-empty part of it.
  std::vector<std::uint32_t> grid_cells_, grid_tile_start_;
  std::vector<std::size_t> grid_colour_tile_;
  IVec tiled_dims_ = IVec::Zero();
  int tiled_k_ = 0;
  bool tiled_periodic_ = false;
  std::vector<long> colour_cells_;
  std::vector<std::size_t> colour_tile_, tile_start_;
};

}  // namespace dca::core
