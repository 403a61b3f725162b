// The probe registry (core/probes/registry.hpp): every registered probe is
// read from /probes/<key>, written back by scene_to_json, reached through
// Scene::probe<Spec>() and built by make_probe with its spec's cadence.
#include <catch2/catch.hpp>

#include <string>

#include "core/probes/probe.hpp"
#include "core/scene_io/scene_json.hpp"
#include "core/simulation.hpp"

using nlohmann::json;

TEST_CASE("Probes: each registered probe parses, round-trips and is built", "[probes][scene]") {
  using namespace dca::core;
  const json base = read_json_file(DCA_SOURCE_DIR "/scenes/free_droplet_quick.json");
  for_each_probe([&](auto tag) {
    using Spec = typename decltype(tag)::type;
    const std::string key(Spec::kKey);
    INFO("probe " << key);
    json j = base;
    j.erase("stop");
    j["probes"] = {{key, {{"every", 7}}}};
    const Scene s = parse_scene(j);
    REQUIRE(s.probe<Spec>() != nullptr);
    CHECK(s.probe<Spec>()->every == 7);
    int others = 0;
    for_each_probe([&](auto other) {
      using Other = typename decltype(other)::type;
      if constexpr (!std::is_same_v<Other, Spec>) others += s.probe<Other>() != nullptr;
    });
    CHECK(others == 0);
    const json back = scene_to_json(s);
    REQUIRE(back["probes"].size() == 1);
    // Every parameter, but those a spec writes only when set (its written()).
    std::size_t written = 0;
    for (const auto& param : Spec::kParams) {
      if constexpr (requires { s.probe<Spec>()->written(param.name); })
        written += s.probe<Spec>()->written(param.name);
      else
        ++written;
    }
    CHECK(back["probes"][key].size() == written);
    CHECK(scene_to_json(parse_scene(back)) == back);
    const auto probe = make_probe<2>(s);
    REQUIRE(probe);
    CHECK(probe->every() == 7);
  });
}

TEST_CASE("Probes: a scene without /probes has none", "[probes][scene]") {
  using namespace dca::core;
  json j = read_json_file(DCA_SOURCE_DIR "/scenes/free_droplet_quick.json");
  j.erase("probes");
  j.erase("stop");
  const Scene s = parse_scene(j);
  CHECK(!s.probe_spec);
  CHECK(s.probe<DropletProbeSpec>() == nullptr);
  CHECK(make_probe<2>(s) == nullptr);
}
