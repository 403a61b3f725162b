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
  double every, window_fraction, exclude_layers, fit_order, pooled;
  static constexpr std::array<ParamSpec<SlipProbeSpec>, 5> kParams{{
      {"every", "steps", 50.0, 1.0, 1e9, false, true, "sampling cadence", &SlipProbeSpec::every},
      {"window_fraction", "-", 0.5, 0.0, 1.0, true, false,
       "central part of the layer's length that is fitted", &SlipProbeSpec::window_fraction},
      {"exclude_layers", "L0", 2.0, 0.0, 100.0, false, false,
       "liquid this close to a wall is left out of the fit", &SlipProbeSpec::exclude_layers},
      {"fit_order", "-", 1.0, 1.0, 2.0, false, true,
       "1: a line u(y) (Couette); 2: a parabola (Poiseuille, a body force along x)",
       &SlipProbeSpec::fit_order},
      {"pooled", "-", 0.0, 0.0, 1.0, false, true,
       "1: also fit the profile pooled over the summary's window (the time-averaged "
       "profile): slip_length_pooled, slip_bottom_pooled, slip_top_pooled, shear_rate_pooled",
       &SlipProbeSpec::pooled},
  }};
  // fit_order and pooled are written only where set, so that scenes from
  // before them keep their run identity.
  bool written(std::string_view key) const {
    if (key == "fit_order") return fit_order != 1.0;
    if (key == "pooled") return pooled != 0.0;
    return true;
  }
};

template <int Dim>
std::unique_ptr<Probe<Dim>> make_probe(const Scene& scene, const SlipProbeSpec& spec);

}  // namespace dca::core
