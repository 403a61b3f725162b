// The sessile-droplet contact-angle probe's scene keys, /probes/sessile (docs/model.md scene 2):
// the measurement is measure_sessile (sessile_probe.hpp), the probe class sessile.cpp.
#pragma once

#include <array>
#include <memory>
#include <string_view>

#include "core/params.hpp"

namespace dca::core {

struct Scene;
template <int Dim>
class Probe;

struct SessileProbeSpec {
  static constexpr std::string_view kKey = "sessile";
  static constexpr std::string_view kSteadySignal = "theta";  // what /stop/steady watches
  double every, surface_threshold, exclude_layers, fit_height_over_L0, macro_from_over_L0;
  static constexpr std::array<ParamSpec<SessileProbeSpec>, 5> kParams{{
      {"every", "steps", 50.0, 1.0, 1e9, false, true, "sampling cadence", &SessileProbeSpec::every},
      {"surface_threshold", "-", 0.75, 0.0, 1.0, true, false,
       "kernel sum below which a liquid particle is on the interface",
       &SessileProbeSpec::surface_threshold},
      {"exclude_layers", "L0", 3.0, 0.0, 20.0, false, false,
       "liquid band above the wall left out of the fit", &SessileProbeSpec::exclude_layers},
      {"fit_height_over_L0", "L0", 10.0, 1.0, 1000.0, false, false,
       "height of the fitted interface above the excluded band",
       &SessileProbeSpec::fit_height_over_L0},
      {"macro_from_over_L0", "L0", 0.0, 0.0, 1000.0, false, false,
       "macroscopic angle: the cap's interface from this height above the wall (0: the forces' "
       "reach)",
       &SessileProbeSpec::macro_from_over_L0},
  }};
};

template <int Dim>
std::unique_ptr<Probe<Dim>> make_probe(const Scene& scene, const SessileProbeSpec& spec);

}  // namespace dca::core
