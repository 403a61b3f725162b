// The probes a scene can name, /probes/<key>: one list, which parsing,
// scene_to_json and `dca params` walk in this order. A probe is its spec
// header core/probes/<key>.hpp (kKey, kSteadySignal, kParams, make_probe) and
// its class in core/probes/<key>.cpp (core/probes/probe.hpp); adding one is
// those two files, its .cpp in core/CMakeLists.txt and its spec here.
#pragma once

#include <cstddef>
#include <type_traits>
#include <utility>
#include <variant>

#include "core/probes/droplet.hpp"
#include "core/probes/sessile.hpp"
#include "core/probes/slip.hpp"
#include "core/probes/tube.hpp"

namespace dca::core {

using ProbeSpec = std::variant<DropletProbeSpec, SessileProbeSpec, SlipProbeSpec, TubeProbeSpec>;

// Calls f(std::type_identity<Spec>{}) for each registered spec, in order.
template <class F>
void for_each_probe(F&& f) {
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (f(std::type_identity<std::variant_alternative_t<I, ProbeSpec>>{}), ...);
  }
  (std::make_index_sequence<std::variant_size_v<ProbeSpec>>{});
}

}  // namespace dca::core
