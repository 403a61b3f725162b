// Neighbour search against brute force (docs/design.md, Tests), as sets of pairs, on
// random clouds and on lattices whose points sit exactly on cell borders.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "core/cell_list.hpp"
#include "core/particles.hpp"

using dca::core::CellList;
using dca::core::Particles;
using dca::core::Phase;

namespace {

using Pairs = std::set<std::pair<std::uint32_t, std::uint32_t>>;

// Brute force over the current (post-build) order, keyed by the stable `id`, with
// the same r^2 expression the cell list uses, so a pair at exactly the radius is
// classified identically by both (the comparison is exact, no tolerance).
template <int Dim>
Pairs brute_force(const Particles<Dim>& p, double radius) {
  Pairs out;
  const double r2max = radius * radius;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = 0; j < p.size(); ++j)
      if ((p.x[i] - p.x[j]).squaredNorm() < r2max) out.insert({p.id[i], p.id[j]});
  return out;
}

template <int Dim>
Pairs cell_pairs(const Particles<Dim>& p, const CellList<Dim>& cl, std::size_t& visits) {
  Pairs out;
  visits = 0;
  bool r2_ok = true;
  for (std::size_t i = 0; i < p.size(); ++i)
    cl.for_each_neighbour(p, i, [&](std::uint32_t j, double r2) {
      ++visits;
      // r2 handed to the callback is the squared distance of that pair.
      r2_ok = r2_ok && r2 == (p.x[i] - p.x[j]).squaredNorm();
      out.insert({p.id[i], p.id[j]});
    });
  CHECK(r2_ok);
  return out;
}

// The pair loops visit, for each cell, the particles of its neighbour_ranges():
// every neighbour of every particle in the cell must lie in one of them, once.
template <int Dim>
void check_cell_ranges(const Particles<Dim>& p, const CellList<Dim>& cl, double radius) {
  bool ok = true;
  typename CellList<Dim>::Ranges ranges;
  for (long c = 0; c < cl.cell_count(); ++c) {
    const auto [cb, ce] = cl.cell_range(c);
    if (cb == ce) continue;
    const int nr = cl.neighbour_ranges(c, ranges);
    for (std::uint32_t i = cb; i < ce; ++i)
      for (std::size_t j = 0; j < p.size(); ++j) {
        int hits = 0;
        for (int r = 0; r < nr; ++r) hits += j >= ranges[r].first && j < ranges[r].second;
        if ((p.x[i] - p.x[j]).squaredNorm() < radius * radius) ok = ok && hits == 1;
        ok = ok && hits <= 1;  // ranges never overlap
      }
  }
  CHECK(ok);
}

// The pair loops take each pair once, from the particle whose ranges hold the
// other ahead of it (Range::side), and run the tiles of one colour at once:
// every pair within the radius must be taken exactly once, each non-empty cell
// must have one colour, and two tiles of a colour must never write (to their
// own particles and to those ahead) to one particle.
template <int Dim>
void check_pair_sides(const Particles<Dim>& p, const CellList<Dim>& cl, double radius) {
  using CL = CellList<Dim>;
  const std::size_t n = p.size();
  std::vector<int> taken(n * n, 0);
  typename CL::Ranges ranges;
  for (long c = 0; c < cl.cell_count(); ++c) {
    const auto [cb, ce] = cl.cell_range(c);
    const int nr = cl.neighbour_ranges(c, ranges);
    for (std::uint32_t i = cb; i < ce; ++i)
      for (int r = 0; r < nr; ++r) {
        if (ranges[r].side == CL::kBehind) continue;
        for (std::uint32_t j = ranges[r].first; j < ranges[r].second; ++j) {
          if (ranges[r].side == CL::kOwnRow && j <= i) continue;
          dca::core::Vec<Dim> dx = p.x[i] - p.x[j];
          dx[0] -= ranges[r].shift;
          if (dx.squaredNorm() < radius * radius) ++taken[std::min(i, j) * n + std::max(i, j)];
        }
      }
  }
  bool once = true;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      dca::core::Vec<Dim> dx = p.x[i] - p.x[j];
      if (cl.periodic()) dx[0] -= cl.period() * std::round(dx[0] / cl.period());
      once = once && taken[i * n + j] == (dx.squaredNorm() < radius * radius ? 1 : 0);
    }
  CHECK(once);
  std::vector<int> colours(cl.cell_count(), 0);
  bool disjoint = true;
  for (int k = 0; k < cl.colour_count(); ++k) {
    std::vector<long> owner(n, -1);  // the tile of this colour that writes to j
    for (std::size_t u = cl.colour_tile(k); u < cl.colour_tile(k + 1); ++u)
      for (std::size_t t = cl.tile_start(u); t < cl.tile_start(u + 1); ++t) {
        const long c = cl.colour_cells()[t];
        ++colours[c];
        const int nr = cl.neighbour_ranges(c, ranges);
        for (int r = 0; r < nr; ++r) {
          if (ranges[r].side == CL::kBehind) continue;
          const std::uint32_t b =
              ranges[r].side == CL::kOwnRow ? cl.cell_range(c).first : ranges[r].first;
          for (std::uint32_t j = b; j < ranges[r].second; ++j) {
            disjoint = disjoint && (owner[j] == -1 || owner[j] == static_cast<long>(u));
            owner[j] = static_cast<long>(u);
          }
        }
      }
  }
  CHECK(disjoint);
  bool coloured = true;
  for (long c = 0; c < cl.cell_count(); ++c) {
    const auto [cb, ce] = cl.cell_range(c);
    coloured = coloured && colours[c] == (cb == ce ? 0 : 1);
  }
  CHECK(coloured);
}

template <int Dim>
void check_against_brute_force(Particles<Dim>& p, double radius, int cells_per_radius);

template <int Dim>
void check_against_brute_force(Particles<Dim>& p, double radius) {
  // Cells of the radius and of half of it must find the same pairs.
  for (int k : {1, 2}) {
    CAPTURE(k);
    Particles<Dim> q = p;
    check_against_brute_force(q, radius, k);
  }
}

template <int Dim>
void check_against_brute_force(Particles<Dim>& p, double radius, int cells_per_radius) {
  // Brute force in the original order (by id), then again after the build's
  // reordering: both must equal the cell list's pairs.
  const Pairs before = brute_force(p, radius);
  std::vector<dca::core::Vec<Dim>> x_by_id(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) x_by_id[p.id[i]] = p.x[i];
  CellList<Dim> cl;
  cl.build(p, radius, cells_per_radius);
  check_cell_ranges(p, cl, radius);
  check_pair_sides(p, cl, radius);
  // build() permutes every field consistently: each id still has its position.
  bool positions_ok = true;
  for (std::size_t i = 0; i < p.size(); ++i)
    positions_ok = positions_ok && p.x[i] == x_by_id[p.id[i]];
  REQUIRE(positions_ok);
  std::size_t visits = 0;
  const Pairs found = cell_pairs(p, cl, visits);
  CHECK(visits == found.size());  // no pair visited twice
  const Pairs after = brute_force(p, radius);
  CHECK((after == before));
  // Report the first few misses, if any, for diagnosis.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> missing, extra;
  std::set_difference(before.begin(), before.end(), found.begin(), found.end(),
                      std::back_inserter(missing));
  std::set_difference(found.begin(), found.end(), before.begin(), before.end(),
                      std::back_inserter(extra));
  CAPTURE(missing.size(), extra.size(), before.size());
  if (!missing.empty()) {
    const auto [a, b] = missing.front();
    CAPTURE(a, b, x_by_id[a].transpose(), x_by_id[b].transpose(),
            (x_by_id[a] - x_by_id[b]).norm() / radius);
    CHECK(missing.empty());
  }
  CHECK((found == before));
  // Every particle finds itself (r2 = 0).
  bool self_ok = true;
  for (std::size_t i = 0; i < p.size(); ++i)
    self_ok = self_ok && found.count({p.id[i], p.id[i]}) == 1;
  CHECK(self_ok);
}

template <int Dim>
Particles<Dim> random_cloud(std::size_t n, double box, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.5 * box, 0.5 * box);
  Particles<Dim> p;
  for (std::size_t i = 0; i < n; ++i) {
    dca::core::Vec<Dim> x;
    for (int d = 0; d < Dim; ++d) x[d] = u(rng);
    p.add(x, dca::core::Vec<Dim>::Zero(), 1.0, Phase::liquid);
  }
  return p;
}

}  // namespace

TEST_CASE("CellList: 2D random clouds equal brute force", "[neighbours]") {
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    for (double radius : {0.05, 0.13, 0.4, 1.5}) {  // from ~1 to all particles per cell
      CAPTURE(seed, radius);
      auto p = random_cloud<2>(400, 1.0, seed);
      check_against_brute_force(p, radius);
    }
  }
}

TEST_CASE("CellList: 3D random clouds equal brute force", "[neighbours]") {
  for (std::uint32_t seed : {4u, 5u}) {
    for (double radius : {0.08, 0.25}) {
      CAPTURE(seed, radius);
      auto p = random_cloud<3>(500, 1.0, seed);
      check_against_brute_force(p, radius);
    }
  }
}

TEST_CASE("CellList: 2D lattices with points exactly on cell borders equal brute force",
          "[neighbours]") {
  // Lattice spacings that are integer fractions of the radius, so points fall at
  // integer multiples of the cell size from the grid origin (the lowest point),
  // and pairs at exactly the radius (to rounding) are common. Radii that are not
  // exactly representable in binary make (x - lo) / radius land either side of an
  // integer, which is where a cell list can misassign a point.
  for (double radius : {0.1, 0.3, 1.0, 2.5e-5 * 9, 0.7}) {
    for (int per_cell : {1, 2, 3}) {
      for (double offset : {0.0, -0.37, 1e3 * 0.1}) {
        CAPTURE(radius, per_cell, offset);
        Particles<2> p;
        const double s = radius / per_cell;
        const int n = 8 * per_cell;
        for (int i = 0; i < n; ++i)
          for (int j = 0; j < n; ++j)
            p.add(dca::core::Vec<2>(offset + i * s, offset + j * s), dca::core::Vec<2>::Zero(), 1.0,
                  Phase::liquid);
        check_against_brute_force(p, radius);
      }
    }
  }
}

// Regression test for a bug fixed in the engine (the text says how it was): cell_list.hpp assigns
// cells by floor((x - origin) * inv_cell) with inv_cell = 1 / radius. The rounding of that product
// can put a point just below a border into the next cell, e.g. r = 0.1, x = nextafter(0.9, 0) =
// 0.8999999999999999 gives (x - lo) * 10 = 9.0 -> cell 9, while x = nextafter(0.8, 0)
// gives 7.999999999999999 -> cell 7: the two are 0.0999999999999999 < r apart but two cells apart,
// so neither sees the other.
TEST_CASE("CellList: points one ulp either side of cell borders equal brute force",
          "[neighbours]") {
  // Adversarial: each lattice point k * radius also gets copies one ulp below and
  // above it. A pair (k r - ulp, (k+1) r - ulp) is closer than r, so it must be
  // found even when the rounding of (x - lo) / r puts the two points two cells apart.
  for (double radius : {0.1, 0.3, 0.7, 2.25e-4}) {
    CAPTURE(radius);
    Particles<2> p;
    const int n = 12;
    for (int i = 0; i < n; ++i) {
      const double x = i * radius;
      for (double xx : {std::nextafter(x, -1e9), x, std::nextafter(x, 1e9)})
        for (int j = 0; j < 3; ++j)
          p.add(dca::core::Vec<2>(xx, j * radius), dca::core::Vec<2>::Zero(), 1.0, Phase::liquid);
    }
    check_against_brute_force(p, radius);
  }
}

TEST_CASE("CellList: 3D lattice on cell borders equals brute force", "[neighbours]") {
  for (double radius : {0.1, 0.3}) {
    CAPTURE(radius);
    Particles<3> p;
    const int n = 7;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k)
          p.add(dca::core::Vec<3>(i * radius, j * radius * 0.5, k * radius),
                dca::core::Vec<3>::Zero(), 1.0, Phase::liquid);
    check_against_brute_force(p, radius);
  }
}

TEST_CASE("CellList: degenerate clouds (one particle, all coincident, a line)", "[neighbours]") {
  {
    Particles<2> p;
    p.add(dca::core::Vec<2>(0.3, -0.2), dca::core::Vec<2>::Zero(), 1.0, Phase::liquid);
    check_against_brute_force(p, 0.1);
  }
  {
    Particles<2> p;
    for (int i = 0; i < 20; ++i)
      p.add(dca::core::Vec<2>(1.0, 1.0), dca::core::Vec<2>::Zero(), 1.0, Phase::liquid);
    check_against_brute_force(p, 0.1);  // 400 pairs, all at r2 = 0
  }
  {
    Particles<2> p;
    for (int i = 0; i < 50; ++i)
      p.add(dca::core::Vec<2>(0.0, 0.03 * i), dca::core::Vec<2>::Zero(), 1.0, Phase::liquid);
    check_against_brute_force(p, 0.1);
  }
}

TEST_CASE("Particles: permute reorders every field together", "[neighbours]") {
  Particles<2> p;
  for (int i = 0; i < 5; ++i)
    p.add(dca::core::Vec<2>(i, -i), dca::core::Vec<2>(10 + i, 0), 1.0 + i,
          i % 2 ? Phase::solid : Phase::liquid);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.rho[i] = 100 + i;
    p.p[i] = 200 + i;
    p.p_vir[i] = 300 + i;
    p.a[i] = dca::core::Vec<2>(0, 400 + i);
  }
  // Twice, to exercise the rotating scratch buffers.
  for (int rep = 0; rep < 2; ++rep) {
    p.permute({3, 0, 4, 1, 2});
    for (std::size_t k = 0; k < p.size(); ++k) {
      const auto i = p.id[k];
      CHECK(p.x[k] == dca::core::Vec<2>(i, -1.0 * i));
      CHECK(p.v[k] == dca::core::Vec<2>(10.0 + i, 0));
      CHECK(p.a[k] == dca::core::Vec<2>(0, 400.0 + i));
      CHECK(p.m[k] == 1.0 + i);
      CHECK(p.rho[k] == 100.0 + i);
      CHECK(p.p[k] == 200.0 + i);
      CHECK(p.p_vir[k] == 300.0 + i);
      CHECK(p.phase[k] == (i % 2 ? Phase::solid : Phase::liquid));
    }
  }
}

TEST_CASE("CellList: a periodic x finds every pair through its nearest image, once",
          "[neighbours]") {
  // Periods from the shortest allowed (2k+1 cells) to many cells; each pair's
  // separation is the minimum image, and the ranges cover every neighbour once.
  const double radius = 1.0;
  for (int k : {1, 2}) {
    for (double period : {3.0 * radius, 3.7 * radius, 5.5 * radius, 6.5 * radius, 11.3 * radius}) {
      if (period < CellList<2>::min_periodic_cells(k) * radius * (1 + 1e-9) / k) continue;
      CAPTURE(k, period);
      std::mt19937 rng(7);
      std::uniform_real_distribution<double> ux(0.0, period), uy(0.0, 4.0);
      Particles<2> p;
      for (int i = 0; i < 400; ++i)
        p.add({ux(rng), uy(rng)}, dca::core::Vec<2>::Zero(), 1.0, Phase::liquid);
      Pairs expected;
      for (std::size_t i = 0; i < p.size(); ++i)
        for (std::size_t j = 0; j < p.size(); ++j) {
          dca::core::Vec<2> dx = p.x[i] - p.x[j];
          dx[0] -= period * std::round(dx[0] / period);
          if (dx.squaredNorm() < radius * radius) expected.insert({p.id[i], p.id[j]});
        }
      CellList<2> cl;
      cl.set_periodic_x(0.0, period);
      cl.build(p, radius, k);
      Pairs found;
      std::size_t visits = 0;
      bool image_ok = true;
      for (std::size_t i = 0; i < p.size(); ++i)
        cl.for_each_neighbour(p, i, [&](std::uint32_t j, double r2) {
          ++visits;
          dca::core::Vec<2> dx = p.x[i] - p.x[j];
          dx[0] -= period * std::round(dx[0] / period);
          image_ok = image_ok && std::abs(r2 - dx.squaredNorm()) <= 1e-12;
          found.insert({p.id[i], p.id[j]});
        });
      CHECK(image_ok);
      CHECK(visits == found.size());
      CHECK((found == expected));
      check_pair_sides(p, cl, radius);
      // Positions leaving the period come back into it.
      CHECK(cl.wrap_x(period + 0.25) == Approx(0.25));
      CHECK(cl.wrap_x(-0.25) == Approx(period - 0.25));
    }
  }
}
