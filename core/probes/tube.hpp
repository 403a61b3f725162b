// The capillary-tube meniscus probe's scene keys, /probes/tube (docs/model.md scene 3): the
// measurement is measure_tube (tube_probe.hpp), the probe class tube.cpp.
#pragma once

#include <array>
#include <memory>
#include <string_view>

#include "core/params.hpp"

namespace dca::core {

struct Scene;
template <int Dim>
class Probe;

struct TubeProbeSpec {
  static constexpr std::string_view kKey = "tube";
  static constexpr std::string_view kSteadySignal =
      "";  // its own stop rule (stop_*), not /stop/steady
  double every, exclude_layers, speed_window, skip_travel, speed_tol, gamma, stop_stderr,
      stop_min_samples, stop_window, macro_from_over_L0, local_width_over_L0;
  static constexpr std::array<ParamSpec<TubeProbeSpec>, 11> kParams{{
      {"every", "steps", 100.0, 1.0, 1e9, false, true, "sampling cadence", &TubeProbeSpec::every},
      {"exclude_layers", "L0", 3.0, 0.0, 100.0, false, false,
       "near-wall angle: liquid columns next to each wall left out of its fit",
       &TubeProbeSpec::exclude_layers},
      {"speed_window", "s", 1e-3, 0.0, 1e3, true, false,
       "contact-line speed: least-squares slope over this window", &TubeProbeSpec::speed_window},
      {"skip_travel", "m", 3e-4, 0.0, 1.0, false, false,
       "stable: the substrate has moved at least this far", &TubeProbeSpec::skip_travel},
      {"speed_tol", "-", 0.3, 0.0, 10.0, true, false,
       "stable: |v_t / v - 1| below this on both walls", &TubeProbeSpec::speed_tol},
      {"gamma", "N/m", 0.28, 0.0, 100.0, true, false,
       "surface tension for Ca (from the surface-tension calibration)", &TubeProbeSpec::gamma},
      {"stop_stderr", "deg", 0.0, 0.0, 90.0, false, false,
       "steady stop: end the run once theta_d's standard error is below this and its two "
       "halves agree (0 = run the whole travel)",
       &TubeProbeSpec::stop_stderr},
      {"stop_min_samples", "-", 30.0, 4.0, 1e9, false, true,
       "steady stop: at least this many stable samples", &TubeProbeSpec::stop_min_samples},
      {"stop_window", "s", 0.0, 0.0, 1e3, false, false,
       "steady stop: compare the last two windows of this length (0 = the two halves of "
       "all stable samples)",
       &TubeProbeSpec::stop_window},
      {"macro_from_over_L0", "L0", 0.0, 0.0, 1000.0, false, false,
       "macroscopic angle: the meniscus from this far from each wall (0: the forces' reach)",
       &TubeProbeSpec::macro_from_over_L0},
      {"local_width_over_L0", "L0", 10.0, 1.0, 1000.0, false, false,
       "near-wall angle: width of the interface fitted beyond the excluded columns",
       &TubeProbeSpec::local_width_over_L0},
  }};
};

template <int Dim>
std::unique_ptr<Probe<Dim>> make_probe(const Scene& scene, const TubeProbeSpec& spec);

}  // namespace dca::core
