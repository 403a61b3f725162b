// Enumerated options and short names (core/options.hpp, core/scene_io/aliases.hpp):
// each table is what parsing, scene output and `dca params` read, so a value
// the table lists must parse and be written back under the same name.
#include <catch2/catch.hpp>

#include <algorithm>
#include <set>
#include <string>

#include "core/errors.hpp"
#include "core/options.hpp"
#include "core/scene_io/aliases.hpp"
#include "core/scene_io/scene_json.hpp"
#include "studies/study_spec.hpp"

using nlohmann::json;

namespace {

const std::string kTube = std::string(DCA_SOURCE_DIR) + "/scenes/capillary_tube.json";

// The value at a dotted path of a scene's JSON.
json at_path(const json& j, const std::string& dotted) {
  std::string s = "/" + dotted;
  for (auto& c : s)
    if (c == '.') c = '/';
  return j.at(json::json_pointer(s));
}

template <class E, std::size_t N>
void check_table(const dca::core::EnumOption<E, N>& o) {
  std::set<std::string_view> names;
  for (const auto& v : o.values) {
    CHECK(names.insert(v.name).second);
    REQUIRE(o.find(v.name).has_value());
    CHECK(*o.find(v.name) == v.value);
    CHECK(o.name_of(v.value) == v.name);
    CHECK_FALSE(v.description.empty());
  }
  CHECK_FALSE(o.find("no_such_value").has_value());
}

}  // namespace

TEST_CASE("Options: every table maps names and values one to one", "[options]") {
  using namespace dca::core;
  check_table(kKernelTypeOption);
  check_table(kKernelCutoffOption);
  check_table(kPrecisionOption);
  check_table(kDensityOption);
  check_table(kWallPressureOption);
  check_table(kViscousWallOption);
  check_table(kPairLawOption);
  check_table(kInterfacialWeightOption);
  check_table(kPhaseOption);
  check_table(kDirectionOption);
  CHECK(scene_options().size() == 10);
}

TEST_CASE("Options: the pair-law table names each law by its own kName", "[options]") {
  using namespace dca::core;
  CHECK(kPairLawOption.values.size() == std::variant_size_v<PairLaw> - 1);  // all but NoPairForce
  for (const auto& v : kPairLawOption.values) {
    PairLaw law;
    auto pick = [&](auto i) {
      if (v.value == i) law.emplace<i>();
    };
    pick(std::integral_constant<std::size_t, 1>{});
    pick(std::integral_constant<std::size_t, 2>{});
    pick(std::integral_constant<std::size_t, 3>{});
    REQUIRE(law.index() == v.value);
    const char* name =
        std::visit([](const auto& l) { return std::decay_t<decltype(l)>::kName; }, law);
    CHECK(v.name == name);
  }
}

TEST_CASE("Options: every listed value of every scene option parses and is written back",
          "[options][scene]") {
  using namespace dca::core;
  const json tube = read_json_file(kTube);
  // The laminar viscosity's options on the tube that has it (one bulk viscosity).
  const json tube_laminar =
      read_json_file(std::string(DCA_SOURCE_DIR) + "/scenes/capillary_tube_laminar.json");
  for (const auto& o : scene_options()) {
    if (o.key.find("[]") != std::string::npos) continue;  // per-block: below
    for (const auto& [name, description] : o.values) {
      json j = o.key.starts_with("forces.laminar_viscosity.") ? tube_laminar : tube;
      apply_override(j, o.key + "=" + json(name).dump());
      INFO(o.key << " = " << name);
      const json back = scene_to_json(parse_scene(j));
      // Options added after run hashes existed are written only when not at their
      // default (the table's first value), so absent means the default.
      std::string ptr = "/" + o.key;
      std::replace(ptr.begin(), ptr.end(), '.', '/');
      if (back.contains(json::json_pointer(ptr)))
        CHECK(at_path(back, o.key) == name);
      else
        CHECK(name == o.default_name);
    }
  }
  for (const auto& v : kPhaseOption.values) {
    json j = tube;
    j["geometry"]["blocks"][3]["phase"] = v.name;
    CHECK(scene_to_json(parse_scene(j))["geometry"]["blocks"][3]["phase"] == v.name);
  }
}

TEST_CASE("Options: an unknown value is named with its path and the allowed values",
          "[options][scene]") {
  using namespace dca::core;
  json j = read_json_file(kTube);
  j["substrate"]["direction"] = "sideways";
  try {
    parse_scene(j);
    FAIL("no error");
  } catch (const SceneError& e) {
    CHECK(e.path() == "/substrate/direction");
    CHECK(std::string(e.what()).find(
              "unknown direction 'sideways'; allowed: advancing, receding") != std::string::npos);
  }
}

TEST_CASE("Aliases: --set and study specs share one table, and each alias reaches its key",
          "[options][overrides]") {
  using namespace dca::core;
  const json tube = read_json_file(kTube);
  for (const auto& a : scene_aliases()) {
    INFO(a.name);
    CHECK(dca::studies::expand_param(std::string(a.name)) == a.path);
    CHECK(expand_alias(std::string(a.name)) == a.path);
    json j = tube;
    const json value = a.name == "direction" ? json("receding") : json(1e-4);
    apply_override(j, std::string(a.name) + "=" + value.dump());
    CHECK(at_path(j, std::string(a.path)) == value);
  }
  CHECK(expand_alias("material.rho0") == "material.rho0");
  const Scene s = load_scene(kTube, {"speed=0.02", "direction=receding"});
  REQUIRE(s.substrate);
  CHECK(s.substrate->speed == 0.02);
  CHECK(s.substrate->direction == Direction::receding);
}

TEST_CASE("Options: kernel.cutoff is written only when smooth (run identities stay)",
          "[options][scene]") {
  using namespace dca::core;
  json j = read_json_file(kTube);
  CHECK_FALSE(scene_to_json(parse_scene(j)).at("kernel").contains("cutoff"));
  apply_override(j, "kernel.cutoff=\"smooth\"");
  CHECK(scene_to_json(parse_scene(j)).at("kernel").at("cutoff") == "smooth");
  apply_override(j, "kernel.cutoff=\"soft\"");
  CHECK_THROWS_WITH(parse_scene(j), Catch::Contains("/kernel/cutoff"));
}
