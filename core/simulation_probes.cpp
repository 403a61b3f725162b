// The measurements a Simulation offers its probes: the pair-force virial, the
// droplet and sessile measurements, the neighbour count and VTK output.
#include <omp.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/simulation.hpp"
#include "core/vtk_writer.hpp"

namespace dca::core {
namespace {

// A measurement called on a scene without its probe (tests, dca bench) uses
// the probe's defaults.
template <class Spec>
Spec spec_or_default(const Scene& scene) {
  const Spec* spec = scene.probe<Spec>();
  return spec ? *spec : with_defaults<Spec>();
}

}  // namespace

// Only for the particles in `which`: a pair loop of its own, as costly as a
// step's for all particles (the probe's 2.2 ms a sample on the quick drop).
template <int Dim>
void Simulation<Dim>::compute_virial_pressure(const std::vector<std::uint32_t>& which) {
  std::visit(
      [&](const auto& law) {
        using Law = std::decay_t<decltype(law)>;
        const long n = static_cast<long>(which.size());
        if constexpr (!Law::enabled) {
          for (long k = 0; k < n; ++k) p_.p_vir[which[k]] = 0;
        } else {
          const double rf2 = law.range() * law.range();
#pragma omp parallel for schedule(static) \
    num_threads(scene_.threads ? scene_.threads : omp_get_max_threads())
          for (long k = 0; k < n; ++k) {
            const std::uint32_t i = which[k];
            const V xi = p_.x[i];
            double w = 0;
            cells_.for_each_range(xi, [&](std::uint32_t b, std::uint32_t e, const V& xs) {
              for (std::uint32_t j = b; j < e; ++j) {
                const double r2 = (xs - p_.x[j]).squaredNorm();
                if (r2 == 0.0 || r2 >= rf2) continue;
                const double r = std::sqrt(r2);
                w += alpha_.of(p_.phase[i], p_.phase[j]) * law.f(r) * r;
              }
            });
            // Virial: P = n / (2 Dim) sum_j r_ij F_ij, n = rho_i / m_i.
            p_.p_vir[i] = p_.rho[i] / p_.m[i] / (2.0 * Dim) * w;
          }
        }
      },
      law_);
}

template <int Dim>
double Simulation<Dim>::neighbours_mean() {
  const double rc2 = kernel_.support() * kernel_.support();
  double total = 0;
  for (std::size_t i = 0; i < p_.size(); ++i)
    cells_.for_each_neighbour(p_, i,
                              [&](std::uint32_t, double r2) { total += (r2 > 0.0 && r2 < rc2); });
  return total / static_cast<double>(p_.size());
}

template <int Dim>
DropletMeasurement Simulation<Dim>::measure_droplet() {
  const auto* spec = scene_.probe<DropletProbeSpec>();
  const double margin = spec ? spec->bulk_margin_over_h * h_ : 3 * h_;
  const DropletBulk<Dim> bulk = droplet_bulk<Dim>(p_, margin);
  compute_virial_pressure(bulk.bulk);
  return dca::core::measure_droplet<Dim>(p_, bulk, scene_.resolution.L0);
}

// The probes find their walls relative to the liquid's centre of mass.
template <int Dim>
typename Simulation<Dim>::V Simulation<Dim>::liquid_centroid() const {
  V c = V::Zero();
  double mass = 0;
  for (std::size_t i = 0; i < p_.size(); ++i)
    if (p_.phase[i] == Phase::liquid) c += p_.m[i] * p_.x[i], mass += p_.m[i];
  return mass > 0 ? V(c / mass) : c;
}

template <int Dim>
SessileMeasurement Simulation<Dim>::measure_sessile() {
  if constexpr (Dim != 2) {
    throw std::logic_error("the sessile probe is 2D");
  } else {
    compute_kernel_sum();
    // The wall line: the top of the highest solid block below the liquid's centroid.
    const double yc = liquid_centroid()[1];
    double y_wall = -kInf;
    for (const auto& reg : solids_) {
      const double top = reg.hi_now()[1];
      if (top <= yc) y_wall = std::max(y_wall, top);
    }
    const SessileProbeSpec spec = spec_or_default<SessileProbeSpec>(scene_);
    if (!std::isfinite(y_wall)) {
      SessileMeasurement m;
      m.left.error = m.right.error = "no solid below the liquid";
      m.theta_mean = std::numeric_limits<double>::quiet_NaN();
      return m;
    }
    return dca::core::measure_sessile(p_, spec, scene_.resolution.L0, y_wall, search_radius_);
  }
}

template <int Dim>
std::optional<SlipWalls> Simulation<Dim>::slip_walls() const {
  if constexpr (Dim != 2) {
    throw std::logic_error("the slip probe is 2D");
  } else {
    const double yc = liquid_centroid()[1];
    // The walls: the nearest solid block below and above the liquid's centroid.
    const SolidRegion *bot = nullptr, *top = nullptr;
    for (const auto& reg : solids_) {
      if (reg.hi_now()[1] <= yc && (!bot || reg.hi_now()[1] > bot->hi_now()[1])) bot = &reg;
      if (reg.lo_now()[1] >= yc && (!top || reg.lo_now()[1] < top->lo_now()[1])) top = &reg;
    }
    if (!bot || !top) return std::nullopt;
    return SlipWalls{bot->hi_now()[1], top->lo_now()[1], bot->factor * bot->v[0],
                     top->factor * top->v[0]};
  }
}

template <int Dim>
SlipMeasurement Simulation<Dim>::measure_slip() {
  SlipMeasurement m;
  if constexpr (Dim != 2) {
    throw std::logic_error("the slip probe is 2D");
  } else {
    const auto w = slip_walls();
    if (!w) {
      m.error = "the slip channel needs a solid block below and above the liquid";
      return m;
    }
    return dca::core::measure_slip(p_, spec_or_default<SlipProbeSpec>(scene_), scene_.resolution.L0,
                                   *w);
  }
}

template <int Dim>
TubeMeasurement Simulation<Dim>::measure_tube() {
  TubeMeasurement m;
  if constexpr (Dim != 2) {
    throw std::logic_error("the tube probe is 2D");
  } else {
    const double xc = liquid_centroid()[0];
    // The side walls: the nearest solid block left and right of the centroid.
    double xl = -kInf, xr = kInf;
    for (const auto& reg : solids_) {
      if (reg.hi_now()[0] <= xc) xl = std::max(xl, reg.hi_now()[0]);
      if (reg.lo_now()[0] >= xc) xr = std::min(xr, reg.lo_now()[0]);
    }
    if (!std::isfinite(xl) || !std::isfinite(xr)) {
      m.error = "the tube probe needs a solid wall on each side of the liquid";
      return m;
    }
    return dca::core::measure_tube(p_, spec_or_default<TubeProbeSpec>(scene_), scene_.resolution.L0,
                                   xl, xr, search_radius_);
  }
}

template <int Dim>
void Simulation<Dim>::write_vtk(const std::string& path) const {
  write_vtk_points<Dim>(p_, path);
}

// The rest of Simulation<2> is instantiated in simulation.cpp.
template void Simulation<2>::compute_virial_pressure(const std::vector<std::uint32_t>&);
template double Simulation<2>::neighbours_mean();
template DropletMeasurement Simulation<2>::measure_droplet();
template SessileMeasurement Simulation<2>::measure_sessile();
template Simulation<2>::V Simulation<2>::liquid_centroid() const;
template SlipMeasurement Simulation<2>::measure_slip();
template TubeMeasurement Simulation<2>::measure_tube();
template void Simulation<2>::write_vtk(const std::string&) const;

}  // namespace dca::core
