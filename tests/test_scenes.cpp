// Scene files: JSON round trip of the resolved scene, and a one-step smoke run
// of every file in scenes/ (docs/design.md, Tests; PySPH's "every example is smoke-run").
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "core/scene_io/scene_json.hpp"
#include "core/simulation.hpp"

using nlohmann::json;

namespace {

std::vector<std::string> scene_files() {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(std::string(DCA_SOURCE_DIR) + "/scenes"))
    if (e.is_regular_file() && e.path().extension() == ".json") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST_CASE("Scene files: the scenes folder holds the free droplet scenes", "[scene][smoke]") {
  const auto files = scene_files();
  auto has = [&](const std::string& name) {
    return std::any_of(files.begin(), files.end(), [&](const std::string& f) {
      return std::filesystem::path(f).filename() == name;
    });
  };
  CHECK(has("free_droplet.json"));
  CHECK(has("free_droplet_quick.json"));
}

TEST_CASE("Scene files: resolved JSON round-trips through parse_scene", "[scene][roundtrip]") {
  for (const auto& file : scene_files()) {
    CAPTURE(file);
    const json j1 = dca::core::scene_to_json(dca::core::load_scene(file));
    const json j2 = dca::core::scene_to_json(dca::core::parse_scene(j1));
    // Exact: numbers are stored as doubles and nlohmann keeps them bit for bit.
    CHECK(j1 == j2);
    // The resolved form fills every default, so it is a fixed point of the
    // text round trip as well.
    CHECK(dca::core::scene_to_json(dca::core::parse_scene(json::parse(j1.dump()))) == j1);
    // And the file's own values survive: every number the file sets appears with
    // the same value in the resolved scene (except "description", not stored).
    const json raw = dca::core::read_json_file(file);
    const json flat_raw = raw.flatten(), flat_res = j1.flatten();
    for (auto it = flat_raw.begin(); it != flat_raw.end(); ++it) {
      if (it.key() == "/description") continue;
      CAPTURE(it.key());
      REQUIRE(flat_res.contains(it.key()));
      if (it.value().is_number())
        CHECK(flat_res[it.key()].get<double>() == it.value().get<double>());
      else
        CHECK(flat_res[it.key()] == it.value());
    }
  }
}

TEST_CASE("Scene: a scene using every option round-trips", "[scene][roundtrip]") {
  const json j = json::parse(R"({
    "name": "everything",
    "threads": 2,
    "material": { "rho0": 1000, "sound_speed": 5, "chi": 7.5, "eta": 0.013 },
    "resolution": { "L0": 2e-5, "h_over_L0": 2.5 },
    "kernel": { "type": "gaussian", "cutoff_over_h": 3.5 },
    "forces": {
      "pressure": {},
      "artificial_viscosity": { "alpha": 0.5, "beta": 0.1 },
      "pair_force": { "law": "liu_meakin_huang", "alpha1": 1e-4, "alpha2": 2e-4, "S": 0.01, "h1_over_h": 0.3 },
      "gravity": { "gx": 0.5, "gy": -9.8 }
    },
    "geometry": {
      "domain_margin": 5,
      "blocks": [
        { "phase": "liquid", "origin": [1e-4, 2e-4], "cells": [10, 7], "velocity": [0.01, -0.02] },
        { "phase": "solid", "origin": [0, 0], "cells": [20, 3] }
      ]
    },
    "time": { "dt": 1e-7, "cfl_sound": 0.2, "cfl_force": 0.2, "cfl_viscous": 0.1, "t_max": 1e-3, "max_steps": 500 },
    "probes": { "droplet": { "every": 10, "bulk_margin_over_h": 2 } },
    "stop": { "steady": { "window": 1e-3, "rel_tol": 0.02, "rel_std": 0.05, "t_min": 1e-3, "max_shape_error": 0.05 } },
    "output": { "vtk": { "every": 1e-4, "dir": "out/x" } }
  })");
  const auto s = dca::core::parse_scene(j);
  const json r1 = dca::core::scene_to_json(s);
  const json r2 = dca::core::scene_to_json(dca::core::parse_scene(r1));
  CHECK(r1 == r2);
  // Spot checks that the values went where they belong.
  CHECK(s.threads == 2u);
  CHECK(s.material.chi == 7.5);
  CHECK(s.kernel.cutoff_over_h == 3.5);
  REQUIRE(s.forces.pair_force);
  REQUIRE(std::holds_alternative<dca::core::LiuMeakinHuang>(s.forces.pair_force->law));
  const auto& l = std::get<dca::core::LiuMeakinHuang>(s.forces.pair_force->law);
  CHECK(l.S == 0.01);
  CHECK(l.h1_over_h == 0.3);
  CHECK(l.h2_over_h == dca::core::LiuMeakinHuang::kParams[3].def);  // default kept
  CHECK(s.forces.pair_force->strengths.alpha2 == 2e-4);
  REQUIRE(s.forces.gravity);
  CHECK(s.forces.gravity->gx == 0.5);
  REQUIRE(s.blocks.size() == 2);
  CHECK(s.blocks[1].phase == dca::core::Phase::solid);
  CHECK(s.blocks[0].velocity[1] == -0.02);
  CHECK(s.blocks[0].cells[1] == 7);
  CHECK(s.domain_margin == 5.0);
  CHECK(s.time.max_steps == 500.0);
  CHECK(s.vtk.dir == "out/x");
  REQUIRE(s.steady);
  CHECK(s.steady->rel_std == 0.05);
  CHECK(r1["forces"]["pair_force"]["law"] == "liu_meakin_huang");
}

TEST_CASE("Scene files: every scene loads and runs one step", "[scene][smoke]") {
  const auto files = scene_files();
  REQUIRE(!files.empty());
  for (const auto& file : files) {
    CAPTURE(file);
    auto scene = dca::core::load_scene(file);
    scene.threads = 1;  // one step of <= 3600 particles; the result does not depend on it
    long expected = 0;
    for (const auto& b : scene.blocks) expected += static_cast<long>(b.cells[0]) * b.cells[1];
    dca::core::Simulation<2> sim(scene);
    REQUIRE(static_cast<long>(sim.particles().size()) == expected);
    const bool ok = sim.step();
    CAPTURE(sim.failure_detail());
    CHECK(ok);
    CHECK(sim.steps() == 1);
    CHECK(sim.time() > 0);
    CHECK(sim.dt() > 0);
    CHECK(sim.time() == sim.dt());
    bool finite = true;
    const auto& p = sim.particles();
    for (std::size_t i = 0; i < p.size(); ++i)
      finite = finite && p.x[i].allFinite() && p.v[i].allFinite() && p.a[i].allFinite() &&
               std::isfinite(p.rho[i]);
    CHECK(finite);
  }
}

TEST_CASE("Scene: the quick droplet runs one step with each pair law", "[scene][smoke]") {
  for (const char* law : {"tartakovsky_panchenko", "paper_potential", "liu_meakin_huang"}) {
    CAPTURE(law);
    auto scene =
        dca::core::load_scene(std::string(DCA_SOURCE_DIR) + "/scenes/free_droplet_quick.json",
                              {std::string("forces.pair_force.law=") + law});
    scene.threads = 1;
    dca::core::Simulation<2> sim(scene);
    CHECK(sim.step());
    CHECK(sim.particles().size() == 900u);
  }
}
