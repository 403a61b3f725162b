// The free-droplet probe's scene keys, /probes/droplet (docs/model.md scene 1):
// the measurement is measure_droplet (droplet_probe.hpp), the probe class
// droplet.cpp.
#pragma once

#include <array>
#include <memory>
#include <string_view>

#include "core/params.hpp"

namespace dca::core {

struct Scene;
template <int Dim>
class Probe;

// Bulk pressure (EOS + pair virial), radius, shape error, gamma = P_bulk R /
// (Dim - 1) (Young-Laplace, Eq. 21; one radius in 2D).
struct DropletProbeSpec {
  static constexpr std::string_view kKey = "droplet";
  static constexpr std::string_view kSteadySignal = "gamma";  // what /stop/steady watches
  double every, bulk_margin_over_h;
  static constexpr std::array<ParamSpec<DropletProbeSpec>, 2> kParams{{
      {"every", "steps", 20.0, 1.0, 1e9, false, true, "sampling cadence", &DropletProbeSpec::every},
      {"bulk_margin_over_h", "-", 3.0, 0.0, 100.0, false, false,
       "bulk region: r < R - margin (edge excluded)", &DropletProbeSpec::bulk_margin_over_h},
  }};
};

template <int Dim>
std::unique_ptr<Probe<Dim>> make_probe(const Scene& scene, const DropletProbeSpec& spec);

}  // namespace dca::core
