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
  double every, window_fraction, exclude_layers, fit_order;
  static constexpr std::array<ParamSpec<SlipProbeSpec>, 4> kParams{{
      {"every", "steps", 50.0, 1.0, 1e9, false, true, "sampling cadence", &SlipProbeSpec::every},
      {"window_fraction", "-", 0.5, 0.0, 1.0, true, false,
       "central part of the layer's length that is fitted", &SlipProbeSpec::window_fraction},
      {"exclude_layers", "L0", 2.0, 0.0, 100.0, false, false,
       "liquid this close to a wall is left out of the fit", &SlipProbeSpec::exclude_layers},
      {"fit_order", "-", 1.0, 1.0, 2.0, false, true,
       "1: a line u(y) (Couette); 2: a parabola (Poiseuille, a body force along x)",
       &SlipProbeSpec::fit_order},
  }};
  // fit_order is written only where it is not the line, so that scenes from
  // before it keep their run identity.
  bool written(std::string_view key) const { return key != "fit_order" || fit_order != 1.0; }
};

template <int Dim>
std::unique_ptr<Probe<Dim>> make_probe(const Scene& scene, const SlipProbeSpec& spec);

}  // namespace dca::core
