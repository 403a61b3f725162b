// The slip-channel probe's scene keys, /probes/slip (docs/model.md "Analytic checks"): the
// measurement is measure_slip (slip_probe.hpp), the probe class slip.cpp.
#pragma once

#include <array>
#include <memory>
#include <string_view>

#include "core/params.hpp"

namespace dca::core {

struct Scene;
template <int Dim>
class Probe;

struct SlipProbeSpec {
  static constexpr std::string_view kKey = "slip";
  static constexpr std::string_view kSteadySignal = "slip length";  // what /stop/steady watches
  double every, window_fraction, exclude_layers;
  static constexpr std::array<ParamSpec<SlipProbeSpec>, 3> kParams{{
      {"every", "steps", 50.0, 1.0, 1e9, false, true, "sampling cadence", &SlipProbeSpec::every},
      {"window_fraction", "-", 0.5, 0.0, 1.0, true, false,
       "central part of the layer's length that is fitted", &SlipProbeSpec::window_fraction},
      {"exclude_layers", "L0", 2.0, 0.0, 100.0, false, false,
       "liquid this close to a wall is left out of the fit", &SlipProbeSpec::exclude_layers},
  }};
};

template <int Dim>
std::unique_ptr<Probe<Dim>> make_probe(const Scene& scene, const SlipProbeSpec& spec);

}  // namespace dca::core
