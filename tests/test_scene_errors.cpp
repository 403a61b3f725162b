// Degenerate and bad scene inputs (docs/design.md, Tests; "Scenes and studies"): every
// error is a SceneError naming the JSON pointer of the offending field.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>

#include "core/errors.hpp"
#include "core/scene_io/scene_json.hpp"
#include "core/simulation.hpp"

using dca::core::SceneError;
using nlohmann::json;

namespace {

// The smallest valid scene: one 4 x 4 liquid block with the pressure force.
json base_scene() {
  return json::parse(R"({
    "name": "t",
    "forces": { "pressure": {}, "pair_force": { "law": "tartakovsky_panchenko", "alpha1": 5.42e-4 } },
    "geometry": { "blocks": [ { "phase": "liquid", "origin": [0, 0], "cells": [4, 4] } ] }
  })");
}

// Runs f and returns the SceneError it throws; fails the test if it throws
// nothing or something else.
template <class F>
SceneError scene_error_of(F&& f) {
  try {
    f();
  } catch (const SceneError& e) {
    return e;
  } catch (const std::exception& e) {
    FAIL("expected dca::core::SceneError, got another exception: " << e.what());
  }
  FAIL("expected dca::core::SceneError, nothing was thrown");
  return SceneError("", "");
}

struct TempFile {
  std::filesystem::path path;
  explicit TempFile(const std::string& content) {
    std::random_device rd;
    path = std::filesystem::temp_directory_path() /
           ("dca_test_scene_" + std::to_string(rd()) + ".json");
    std::ofstream(path, std::ios::binary) << content;
  }
  ~TempFile() {
    std::error_code ec;
    std::filesystem::remove(path, ec);
  }
};

struct BadInput {
  const char* what;
  std::function<void(json&)> edit;
  const char* path;     // expected SceneError::path()
  const char* message;  // a fragment the message must contain
};

}  // namespace

TEST_CASE("parse_scene: the minimal scene is valid", "[scene][errors]") {
  const auto s = dca::core::parse_scene(base_scene());
  CHECK(s.blocks.size() == 1);
  CHECK(s.blocks[0].cells[0] == 4);
  CHECK(s.forces.pressure);
  REQUIRE(s.forces.pair_force);
  CHECK(s.forces.pair_force->strengths.alpha1 == 5.42e-4);
}

TEST_CASE("parse_scene: bad inputs name their JSON path", "[scene][errors]") {
  const BadInput cases[] = {
      // Unknown keys, with a did-you-mean hint for a near miss.
      {"unknown top-level key", [](json& j) { j["materal"] = json::object(); }, "/materal",
       "did you mean 'material'"},
      {"unknown nested key",
       [](json& j) {
         j["resolution"] = {{"h_over_l0", 3.0}};
       },
       "/resolution/h_over_l0", "did you mean 'h_over_L0'"},
      {"unknown pair-force parameter", [](json& j) { j["forces"]["pair_force"]["alpha"] = 1e-4; },
       "/forces/pair_force/alpha", "did you mean 'alpha1'"},
      {"unknown force", [](json& j) { j["forces"]["gravit"] = json::object(); }, "/forces/gravit",
       "did you mean 'gravity'"},
      {"unknown block key",
       [](json& j) {
         j["geometry"]["blocks"][0]["cell"] = {4, 4};
       },
       "/geometry/blocks/0/cell", "did you mean 'cells'"},
      {"far-off unknown key, no hint", [](json& j) { j["zzzzzzzzzz"] = 1; }, "/zzzzzzzzzz",
       "unknown key"},
      // Wrong types.
      {"string for a number",
       [](json& j) {
         j["material"] = {{"rho0", "997"}};
       },
       "/material/rho0", "expected a number"},
      {"number for an object", [](json& j) { j["resolution"] = 5; }, "/resolution",
       "expected an object"},
      {"number for a string", [](json& j) { j["name"] = 3; }, "/name", "expected a string"},
      {"bool for a number",
       [](json& j) {
         j["time"] = {{"dt", true}};
       },
       "/time/dt", "expected a number"},
      {"cells not an array", [](json& j) { j["geometry"]["blocks"][0]["cells"] = 4; },
       "/geometry/blocks/0/cells", "expected an array"},
      {"cells of the wrong length",
       [](json& j) {
         j["geometry"]["blocks"][0]["cells"] = {4, 4, 4};
       },
       "/geometry/blocks/0/cells", "expected an array of 2"},
      // Out of range.
      {"negative eta",
       [](json& j) {
         j["material"] = {{"eta", -0.04}};
       },
       "/material/eta", "out of range"},
      {"zero eta (open bound)",
       [](json& j) {
         j["material"] = {{"eta", 0.0}};
       },
       "/material/eta", "out of range"},
      {"h_over_L0 = 0",
       [](json& j) {
         j["resolution"] = {{"h_over_L0", 0.0}};
       },
       "/resolution/h_over_L0", "out of range"},
      {"h_over_L0 < 0",
       [](json& j) {
         j["resolution"] = {{"h_over_L0", -3.0}};
       },
       "/resolution/h_over_L0", "out of range"},
      {"L0 = 0",
       [](json& j) {
         j["resolution"] = {{"L0", 0.0}};
       },
       "/resolution/L0", "out of range"},
      {"kernel cut-off below 1 h",
       [](json& j) {
         j["kernel"] = {{"cutoff_over_h", 0.5}};
       },
       "/kernel/cutoff_over_h", "out of range"},
      {"negative alpha1", [](json& j) { j["forces"]["pair_force"]["alpha1"] = -1e-4; },
       "/forces/pair_force/alpha1", "out of range"},
      {"non-integer cells",
       [](json& j) {
         j["geometry"]["blocks"][0]["cells"] = {30.5, 30};
       },
       "/geometry/blocks/0/cells/0", "integer"},
      {"zero cells",
       [](json& j) {
         j["geometry"]["blocks"][0]["cells"] = {4, 0};
       },
       "/geometry/blocks/0/cells/1", "out of range"},
      {"non-integer probe cadence",
       [](json& j) {
         j["probes"] = {{"droplet", {{"every", 2.5}}}};
       },
       "/probes/droplet/every", "integer"},
      {"dimension 3", [](json& j) { j["dimension"] = 3; }, "/dimension", "dimension"},
      {"non-integer threads", [](json& j) { j["threads"] = 1.5; }, "/threads", "integer"},
      {"name with a path separator", [](json& j) { j["name"] = "a/b"; }, "/name",
       "path separators"},
      {"empty name", [](json& j) { j["name"] = ""; }, "/name", "non-empty"},
      // Missing or empty sections.
      {"missing forces", [](json& j) { j.erase("forces"); }, "/forces", "required"},
      {"missing geometry", [](json& j) { j.erase("geometry"); }, "/geometry", "required"},
      {"empty blocks", [](json& j) { j["geometry"]["blocks"] = json::array(); }, "/geometry/blocks",
       "non-empty"},
      {"blocks not an array", [](json& j) { j["geometry"]["blocks"] = json::object(); },
       "/geometry/blocks", "non-empty array"},
      {"block without cells", [](json& j) { j["geometry"]["blocks"][0].erase("cells"); },
       "/geometry/blocks/0/cells", "required"},
      {"two blocks in the same place",
       [](json& j) { j["geometry"]["blocks"].push_back(j["geometry"]["blocks"][0]); },
       "/geometry/blocks/1", "overlaps block 0"},
      {"a solid block half inside a liquid one",
       [](json& j) {
         j["geometry"]["blocks"].push_back(
             {{"phase", "solid"}, {"origin", {5e-5, 5e-5}}, {"cells", {4, 4}}});
       },
       "/geometry/blocks/1", "overlaps block 0"},
      // Blocks by size and the periodic axis.
      {"block with cells and size",
       [](json& j) {
         j["geometry"]["blocks"][0]["size"] = {1e-4, 1e-4};
       },
       "/geometry/blocks/0/size", "not both"},
      {"size not a whole number of L0",
       [](json& j) {
         j["geometry"]["blocks"][0].erase("cells");
         j["geometry"]["blocks"][0]["size"] = {1.3e-4, 1e-4};
       },
       "/geometry/blocks/0/size/0", "whole number"},
      {"block straddling the period",
       [](json& j) {
         j["geometry"]["periodic_x"] = {0.0, 5e-5};
       },
       "/geometry/blocks/0", "across the period"},
      {"period the wrong way round",
       [](json& j) {
         j["geometry"]["periodic_x"] = {1e-3, 0.0};
       },
       "/geometry/periodic_x", "x_hi > x_lo"},
      {"negative wall slip length",
       [](json& j) {
         j["forces"]["laminar_viscosity"] = {{"wall", "navier"}, {"slip_length", -1e-5}};
       },
       "/forces/laminar_viscosity/slip_length", "allowed"},
      {"navier wall without solid pairs",
       [](json& j) {
         j["forces"]["laminar_viscosity"] = {{"wall", "navier"}, {"solid_pairs", 0}};
       },
       "/forces/laminar_viscosity/solid_pairs", "navier"},
      // Unknown names.
      {"unknown pair law", [](json& j) { j["forces"]["pair_force"]["law"] = "lennard_jones"; },
       "/forces/pair_force/law", "unknown law"},
      {"unknown kernel type",
       [](json& j) {
         j["kernel"] = {{"type", "wendland"}};
       },
       "/kernel/type", "unknown kernel"},
      {"unknown phase", [](json& j) { j["geometry"]["blocks"][0]["phase"] = "gas"; },
       "/geometry/blocks/0/phase", "unknown phase"},
      // Inconsistent combinations.
      {"steady stop without a droplet probe",
       [](json& j) {
         j["stop"] = {{"steady", json::object()}};
       },
       "/stop/steady", "needs a probe"},
      {"pressure with parameters",
       [](json& j) {
         j["forces"]["pressure"] = {{"k", 1}};
       },
       "/forces/pressure/k", "unknown key"},
  };
  for (const auto& c : cases) {
    CAPTURE(c.what);
    json j = base_scene();
    c.edit(j);
    const SceneError e = scene_error_of([&] { dca::core::parse_scene(j); });
    CAPTURE(e.what());
    CHECK(e.path() == c.path);
    CHECK(std::string(e.what()).find(c.message) != std::string::npos);
    // The message starts with the path, so a user sees where without the field.
    CHECK(std::string(e.what()).rfind(std::string(c.path) + ": ", 0) == 0);
  }
}

TEST_CASE("Simulation: a period too short for the neighbour search is a SceneError",
          "[scene][errors]") {
  json j = base_scene();
  // 4 cells of the default 25 um over a 0.1 mm period: the search radius is 9 L0.
  j["geometry"]["periodic_x"] = {0.0, 1e-4};
  const dca::core::Scene s = dca::core::parse_scene(j);
  const SceneError e = scene_error_of([&] { dca::core::Simulation<2> sim(s); });
  CAPTURE(e.what());
  CHECK(e.path() == "/geometry/periodic_x");
  CHECK(std::string(e.what()).find("too short") != std::string::npos);
}

TEST_CASE("parse_scene: a top-level value that is not an object", "[scene][errors]") {
  const SceneError e = scene_error_of([] { dca::core::parse_scene(json::array({1, 2})); });
  CHECK(e.path() == "/");
}

TEST_CASE("load_scene: missing, empty, blank, malformed and non-object files", "[scene][errors]") {
  {
    const SceneError e =
        scene_error_of([] { dca::core::load_scene("/nonexistent/dir/scene.json"); });
    CHECK(e.path().empty());
    CHECK(std::string(e.what()).find("cannot open") != std::string::npos);
  }
  for (const char* blank : {"", "  \n\t\r\n"}) {
    TempFile f(blank);
    const SceneError e = scene_error_of([&] { dca::core::load_scene(f.path.string()); });
    CHECK(e.path().empty());
    CHECK(std::string(e.what()).find("is empty") != std::string::npos);
  }
  for (const char* bad :
       {"{", "{\"name\": }", "{\"name\": \"t\",}", "not json at all", "{\"a\": 1} trailing"}) {
    CAPTURE(bad);
    TempFile f(bad);
    const SceneError e = scene_error_of([&] { dca::core::load_scene(f.path.string()); });
    CHECK(e.path().empty());
    CHECK(std::string(e.what()).find("not valid JSON") != std::string::npos);
  }
  {
    TempFile f("[1, 2, 3]");
    const SceneError e = scene_error_of([&] { dca::core::load_scene(f.path.string()); });
    CHECK(e.path() == "/");
  }
  {
    // A valid file with a bad field: the path reaches the user through load_scene.
    json j = base_scene();
    j["material"] = {{"rho0", -1.0}};
    TempFile f(j.dump());
    const SceneError e = scene_error_of([&] { dca::core::load_scene(f.path.string()); });
    CHECK(e.path() == "/material/rho0");
  }
}

// NaN and infinity cannot be written in JSON; the closest input is a number too
// large for a double. Regression test for a bug fixed in the engine (the text says how it was):
// nlohmann::json reports "1e400" as json::out_of_range (error 406, "number overflow"), which is not
// a json::parse_error, so it escapes both apply_override's and read_json_file's catch clauses
// (core/scene_io/overrides.cpp, scene_json.cpp read_json_file) as an untyped nlohmann exception
// instead of a SceneError.
TEST_CASE("Scene input: a number beyond double range is a SceneError", "[scene][errors]") {
  SECTION("through an override") {
    json j = base_scene();
    const SceneError e = scene_error_of([&] {
      dca::core::apply_override(j, "material.rho0=1e400");
      dca::core::parse_scene(j);
    });
    // Either the override or the parser may reject it, as not finite or as a
    // parse error; the path is the field's or, for a text-level error, empty.
    CHECK((e.path() == "/material/rho0" || e.path().empty()));
  }
  SECTION("in a scene file") {
    json j = base_scene();
    std::string text = j.dump();
    text.insert(text.rfind('}'), ", \"threads\": 1e400");
    TempFile f(text);
    const SceneError e = scene_error_of([&] { dca::core::load_scene(f.path.string()); });
    CHECK((e.path() == "/threads" || e.path().empty()));
  }
}

TEST_CASE("apply_override: sets nested values of any JSON type", "[scene][overrides]") {
  json j = base_scene();
  dca::core::apply_override(j, "forces.pair_force.alpha1=3e-4");
  dca::core::apply_override(j, "name=droplet_b");       // not JSON: kept as a string
  dca::core::apply_override(j, "time={\"dt\": 1e-7}");  // an object
  dca::core::apply_override(j, "geometry.blocks=[{\"cells\": [2, 3]}]");  // an array
  dca::core::apply_override(j, "material={}");
  dca::core::apply_override(j, "material.eta=0.013");  // into the object just made
  CHECK(j["forces"]["pair_force"]["alpha1"].get<double>() == 3e-4);
  CHECK(j["name"] == "droplet_b");
  CHECK(j["time"]["dt"].get<double>() == 1e-7);
  CHECK(j["material"]["eta"].get<double>() == 0.013);
  const auto s = dca::core::parse_scene(j);
  CHECK(s.forces.pair_force->strengths.alpha1 == 3e-4);
  CHECK(s.name == "droplet_b");
  CHECK(s.time.dt == 1e-7);
  CHECK(s.material.eta == 0.013);
  REQUIRE(s.blocks.size() == 1);
  CHECK(s.blocks[0].cells[0] == 2);
  CHECK(s.blocks[0].cells[1] == 3);
  // Through load_scene: overrides apply before validation, so a bad override is
  // reported at its path.
  json with_resolution = base_scene();
  with_resolution["resolution"] = {{"L0", 2.5e-5}};
  TempFile f(with_resolution.dump());
  CHECK(dca::core::load_scene(f.path.string(), {"resolution.h_over_L0=2.5"}).resolution.h_over_L0 ==
        2.5);
  const SceneError e =
      scene_error_of([&] { dca::core::load_scene(f.path.string(), {"resolution.h_over_L0=-1"}); });
  CHECK(e.path() == "/resolution/h_over_L0");
}

// Regression test for a bug fixed in the engine (the text says how it was): scene_json.hpp
// documents apply_override as "creating objects as needed", but core/scene_io/overrides.cpp
// descends with node = &(*node)[part], which creates a JSON null, and the next iteration rejects it
// with "override descends into a non-object". So an override cannot add a section the file does not
// have, e.g. "probes.droplet.every=5".
TEST_CASE("apply_override: creates missing intermediate objects", "[scene][overrides]") {
  json j = base_scene();
  REQUIRE_FALSE(j.contains("probes"));
  dca::core::apply_override(j, "probes.droplet.every=5");
  CHECK(j["probes"]["droplet"]["every"] == 5);
  CHECK(dca::core::parse_scene(j).probe<dca::core::DropletProbeSpec>()->every == 5);
}

TEST_CASE("apply_override: indexes arrays by position", "[scene][overrides]") {
  json j = base_scene();
  REQUIRE(j["geometry"]["blocks"].size() >= 1);
  dca::core::apply_override(j, "geometry.blocks.0.velocity=[0.04,0]");
  CHECK(j["geometry"]["blocks"][0]["velocity"] == json::array({0.04, 0}));
  const std::size_t n = j["geometry"]["blocks"].size();
  for (const std::string& bad : {std::to_string(n), std::string("x"), std::string("-1")}) {
    const SceneError e = scene_error_of([&] {
      json k = base_scene();
      dca::core::apply_override(k, "geometry.blocks." + bad + ".velocity=[0,0]");
    });
    CHECK(e.path() == "/geometry/blocks/" + bad);
    CHECK_THAT(e.what(), Catch::Matchers::Contains("allowed 0 to " + std::to_string(n - 1)));
  }
}

TEST_CASE("apply_override: rejects malformed assignments", "[scene][overrides]") {
  struct Bad {
    const char* text;
    const char* path;
  };
  const Bad cases[] = {
      {"no_equals_sign", ""},          {"=5", ""}, {"a..b=1", ""}, {".a=1", ""},
      {"name.first=1", "/name/first"},  // "name" is a string, not an object
  };
  for (const auto& c : cases) {
    CAPTURE(c.text);
    json j = base_scene();
    const SceneError e = scene_error_of([&] { dca::core::apply_override(j, c.text); });
    CHECK(e.path() == c.path);
  }
}

// Regression test for a bug fixed in the engine (the text says how it was): overrides.cpp splits
// the key with std::getline(ss, part, '.'), which yields no final empty part for a trailing dot, so
// "material.eta.=0.01" is silently taken as "material.eta=0.01" instead of failing with "override
// key ... has an empty part" like "a..b" and ".a" do.
TEST_CASE("apply_override: rejects a key with a trailing dot", "[scene][overrides]") {
  json j = base_scene();
  j["material"] = json::object();
  const SceneError e = scene_error_of([&] { dca::core::apply_override(j, "material.eta.=0.01"); });
  CHECK(e.path().empty());
  CHECK(std::string(e.what()).find("empty part") != std::string::npos);
}

TEST_CASE("Simulation: a fixed dt above the CFL limit is rejected at /time/dt",
          "[scene][errors][cfl]") {
  // 12 x 12 block with pressure and viscosity at the Table 1 resolution: the sound
  // limit is 0.25 h / c = 6.25e-6 s (lattice at rest), the viscous h / c = 2.5e-5 s.
  json j = base_scene();
  j["forces"].erase("pair_force");
  j["forces"]["artificial_viscosity"] = json::object();
  j["geometry"]["blocks"][0]["cells"] = {12, 12};
  j["time"] = {{"dt", 1e-5}};
  {
    const auto s = dca::core::parse_scene(j);
    const SceneError e = scene_error_of([&] { dca::core::Simulation<2> sim(s); });
    CHECK(e.path() == "/time/dt");
    CHECK(std::string(e.what()).find("CFL") != std::string::npos);
  }
  // Just below the sound limit (and the force limit of this block, ~7.6e-6 s): accepted.
  j["time"]["dt"] = 6.0e-6;
  const auto s = dca::core::parse_scene(j);
  dca::core::Simulation<2> sim(s);
  CHECK(sim.step());
  CHECK(sim.dt() == 6.0e-6);
}

// Same root cause as "Simulation: dt_limits after construction include the force
// limit" (test_eos_cfl.cpp): the constructor's check sees force = inf.
TEST_CASE("Simulation: a fixed dt above only the force limit is rejected at /time/dt",
          "[scene][errors][cfl]") {
  // 30 x 30 with the default Tartakovsky-Panchenko law: initial a_max ~ 3.2e5 m/s^2
  // gives a force limit 0.25 sqrt(h / a_max) ~ 3.8e-6 s, below the sound limit
  // 6.25e-6 s. dt = 5e-6 s lies between the two.
  json j = base_scene();
  j["forces"]["artificial_viscosity"] = json::object();
  j["geometry"]["blocks"][0]["cells"] = {30, 30};
  j["time"] = {{"dt", 5e-6}};
  const auto s = dca::core::parse_scene(j);
  const SceneError e = scene_error_of([&] { dca::core::Simulation<2> sim(s); });
  CHECK(e.path() == "/time/dt");
}
