// libFuzzer target: the scene parser. The input is read as JSON (parse errors
// are expected) and given to parse_scene, which may throw SceneError only. A
// parsed scene must round-trip: scene_to_json's output parses again to the same
// JSON. The same bytes are also applied as a "key.path=value" override to a
// valid scene (apply_override, then parse_scene), as dca run --set does.
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "core/errors.hpp"
#include "core/scene_io/scene_json.hpp"
#include "tests/fuzz/fuzz_common.hpp"

namespace {

using nlohmann::json;

// scenes/free_droplet_quick.json, shortened: a valid scene for the overrides.
const char* const kBaseScene = R"({
  "name": "free_droplet_quick",
  "material": {"rho0": 997.0, "sound_speed": 3.0, "chi": 7.0, "eta": 0.04},
  "resolution": {"L0": 2.5e-05, "h_over_L0": 3.0},
  "kernel": {"type": "gaussian", "cutoff_over_h": 3.0},
  "forces": {"pressure": {"wall": "symmetric"},
             "artificial_viscosity": {"alpha": 1.0, "beta": 0.0},
             "pair_force": {"law": "tartakovsky_panchenko", "alpha1": 0.000542}},
  "geometry": {"blocks": [{"phase": "liquid", "origin": [0.0, 0.0], "cells": [30, 30]}]},
  "time": {"dt": 0.0, "t_max": 0.03},
  "probes": {"droplet": {"every": 20, "bulk_margin_over_h": 3.0}},
  "stop": {"steady": {"window": 0.002, "rel_tol": 0.01, "t_min": 0.004}}
})";

void check_round_trip(const dca::core::Scene& s) {
  const json once = dca::core::scene_to_json(s);
  json twice;
  try {
    twice = dca::core::scene_to_json(dca::core::parse_scene(once));
  } catch (const dca::core::SceneError& e) {
    dca::fuzz::finding("scene round trip", std::string("the resolved scene is refused: ") +
                                               e.what() + "\nresolved: " + once.dump());
  }
  if (twice != once)
    dca::fuzz::finding("scene round trip",
                       "resolved scene changed:\n" + once.dump() + "\n" + twice.dump());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  dca::fuzz::expect_only_documented("parse_scene", [&] {
    json j;
    try {
      j = json::parse(text);
    } catch (const json::exception&) {
      return;  // not JSON: load_scene reports it before parse_scene
    }
    try {
      check_round_trip(dca::core::parse_scene(j));
    } catch (const dca::core::SceneError&) {
    }
  });
  if (size > 4096) return 0;
  dca::fuzz::expect_only_documented("apply_override", [&] {
    static const json base = json::parse(kBaseScene);
    json j = base;
    try {
      dca::core::apply_override(j, text);
      check_round_trip(dca::core::parse_scene(j));
    } catch (const dca::core::SceneError&) {
    }
  });
  return 0;
}
