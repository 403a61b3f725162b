// Bad input everywhere a user types or loads (issue 9, part 3): scene and
// study files of every kind of wrong, lab CSV files, and stores that are not
// dca's; each gives an error naming what is wrong, and a store is never
// changed by a command that refused its input.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "calibration/lab_curve.hpp"
#include "core/errors.hpp"
#include "core/scene_io/scene_json.hpp"
#include "studies/study_spec.hpp"
#include "tests/process_helpers.hpp"
#include "tests/temp_path.hpp"

using dca::test::TempPath;
using namespace dca::test;

namespace {

const std::string kScene = std::string(DCA_SOURCE_DIR) + "/scenes/free_droplet_quick.json";

std::string read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// The scene file with `edit` applied to its text (a JSON string
// substitution), loaded; the error text, or "no error".
template <class Load>
std::string error_of(const std::string& text, Load load) {
  TempPath f(".json");
  write_file(f.str(), text);
  try {
    load(f.str());
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no error";
}

std::string scene_error(const std::string& text) {
  return error_of(text, [](const std::string& p) { dca::core::load_scene(p); });
}
std::string spec_error(const std::string& text) {
  return error_of(text, [](const std::string& p) { dca::studies::load_study_spec(p); });
}

std::string deep(int levels, const std::string& leaf) {
  return std::string(levels, '[') + leaf + std::string(levels, ']');
}

// Binary junk with embedded NULs: the length comes from the array, not a count.
constexpr char kJunkBytes[] =
    "\x7f"
    "ELF\x02\x01\x01\x00\xff\xfe\x00\x13\x37 binary";
const std::string kJunk(kJunkBytes, sizeof kJunkBytes - 1);

}  // namespace

TEST_CASE("Bad input: scene files of every kind of wrong name the field or the file",
          "[scene][errors][bad_input]") {
  const std::string scene = read_file(kScene);
  REQUIRE(scene_error(scene) == "no error");
  auto with = [&](const std::string& from, const std::string& to) {
    std::string s = scene;
    const auto at = s.find(from);
    REQUIRE(at != std::string::npos);
    return s.replace(at, from.size(), to);
  };
  // wrong type, unknown key (with a hint), missing required, out of range
  CHECK_THAT(scene_error(with("\"rho0\": 997.0", "\"rho0\": \"water\"")),
             Catch::Contains("/material/rho0"));
  CHECK_THAT(scene_error(with("\"material\"", "\"materail\"")),
             Catch::Contains("materail") && Catch::Contains("did you mean 'material'"));
  CHECK_THAT(scene_error(with("\"cells\"", "\"cels\"")), Catch::Contains("/geometry/blocks/0"));
  CHECK_THAT(scene_error(with("\"rho0\": 997.0", "\"rho0\": -997.0")),
             Catch::Contains("/material/rho0") && Catch::Contains("allowed"));
  // NaN and inf are not JSON, and a number beyond double range is refused by
  // the parser, naming the number
  CHECK_THAT(scene_error(with("997.0", "NaN")), Catch::Contains("not valid JSON"));
  CHECK_THAT(scene_error(with("997.0", "Infinity")), Catch::Contains("not valid JSON"));
  CHECK_THAT(scene_error(with("997.0", "1e999")),
             Catch::Contains("number overflow") && Catch::Contains("1e999"));
  // huge values that would exhaust memory or time
  CHECK_THAT(scene_error(with("{", "{\"threads\": 1e12, ")), Catch::Contains("/threads"));
  CHECK_THAT(scene_error(with("[\n          30,\n          30\n        ]", "[1e5, 1e5]")),
             Catch::Contains("/cells") && Catch::Contains("5e7"));
  // deep nesting: refused before anything walks it recursively
  CHECK_THAT(scene_error(with("\"description\": ", "\"x\": " + deep(100000, "1") + ", \"d\": ")),
             Catch::Contains("nested deeper than 64"));
  CHECK_THAT(scene_error(""), Catch::Contains("is empty"));
  CHECK_THAT(scene_error(kJunk), Catch::Contains("not valid JSON"));
  CHECK_THAT(scene_error("[1, 2]"), Catch::Contains("a scene file must hold a JSON object"));
}

TEST_CASE("Bad input: study specs of every kind of wrong name the field or the file",
          "[study][errors][bad_input]") {
  auto spec = [](const std::string& extra) {
    return "{\"name\": \"s\", \"scene\": \"" + kScene + "\"" + extra + "}";
  };
  REQUIRE(spec_error(spec("")) == "no error");
  CHECK_THAT(spec_error(spec(", \"repeats\": \"three\"")), Catch::Contains("/repeats"));
  CHECK_THAT(spec_error(spec(", \"vary\": {\"param\": \"alpha1\"}")), Catch::Contains("/vary"));
  CHECK_THAT(spec_error(spec(", \"sets\": {}")),
             Catch::Contains("sets") && Catch::Contains("did you mean 'set'"));
  CHECK_THAT(spec_error("{\"name\": \"s\"}"), Catch::Contains("/scene"));
  CHECK_THAT(spec_error(spec(", \"repeats\": 0")),
             Catch::Contains("/repeats") && Catch::Contains("[1, 1000]"));
  CHECK_THAT(spec_error(spec(", \"repeats\": NaN")), Catch::Contains("not valid JSON"));
  CHECK_THAT(spec_error(spec(", \"repeats\": 1e999")), Catch::Contains("number overflow"));
  CHECK_THAT(spec_error(spec(", \"repeats\": 1e300")), Catch::Contains("/repeats"));
  CHECK_THAT(spec_error(spec(", \"vary\": [{\"param\": \"alpha1\", \"range\": {\"from\": 1e-4, "
                             "\"to\": 1e-3, \"count\": 1e9}}]")),
             Catch::Contains("/vary/0/range/count") && Catch::Contains("10000"));
  CHECK_THAT(spec_error(spec(", \"set\": {\"x\": " + deep(100000, "1") + "}")),
             Catch::Contains("nested deeper than 64"));
  CHECK_THAT(spec_error(spec(", \"set\": {\"x\": " + deep(70, "1") + "}")),
             Catch::Contains("nested deeper than 64"));
  CHECK_THAT(spec_error(""), Catch::Contains("is empty"));
  CHECK_THAT(spec_error(kJunk), Catch::Contains("not valid JSON"));
}

TEST_CASE("Bad input: lab CSV files that are empty, binary or mis-shaped name the line",
          "[lab][errors][bad_input]") {
  using dca::calibration::parse_lab_curve;
  auto err = [](const std::string& text) {
    try {
      parse_lab_curve(text, "lab.csv");
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK(err("ca,theta_d\n1e-3,70\n") == "no error");
  CHECK_THAT(err(""), Catch::Contains("lab.csv"));
  CHECK_THAT(err(kJunk), Catch::Contains("lab.csv"));
  CHECK_THAT(err("ca,theta\n1e-3,70\n"), Catch::Contains("theta"));
  CHECK_THAT(err("ca,theta_d\n1e-3,nan\n"), Catch::Contains("lab.csv:2"));
  // Found by fuzz_lab_csv: a denormal speed is > 0 but its Ca underflows to 0.
  CHECK_THAT(
      [] {
        try {
          parse_lab_curve("speed,theta_d\r\n34e-324,7\n", "lab.csv", 1e-3, 0.072);
        } catch (const std::exception& e) {
          return std::string(e.what());
        }
        return std::string("no error");
      }(),
      Catch::Contains("lab.csv:2") && Catch::Contains("gives Ca") && Catch::Contains("Ca > 0"));
  CHECK_THAT(err("ca,theta_d\n1e-3,inf\n"), Catch::Contains("lab.csv:2"));
  CHECK_THAT(err("ca,theta_d\n1e999,70\n"), Catch::Contains("lab.csv:2"));
  CHECK_THAT(err("ca,theta_d\n1e-3,70,5\n"), Catch::Contains("lab.csv:2"));
}

// Needs the dca executable (dca_tests has it; the engine-free sanitizer test
// binary does not).
#ifdef DCA_EXE
TEST_CASE("Bad input: dca refuses a bad spec, a non-SQLite file and a newer store, unchanged",
          "[study][errors][bad_input]") {
  TempPath store(".sqlite"), spec(".json"), bad(".json"), text(".sqlite");
  write_file(spec.str(), "{\"name\": \"ok\", \"scene\": \"" + kScene +
                             "\", \"set\": {\"time.t_max\": 0.0005, \"geometry.blocks\": "
                             "[{\"phase\": \"liquid\", \"cells\": [8, 8]}]}}");
  auto dca_study = [](const std::string& spec_path, const std::string& db) {
    return wait_exit(spawn({DCA_EXE, "study", spec_path, "--db", db, "-q", "--threads", "1"}));
  };
  REQUIRE(dca_study(spec.str(), store.str()) == 0);
  const std::string before = read_file(store.str());
  REQUIRE(!before.empty());
  // A spec with an unknown key, and one that is binary junk: refused, store as it was.
  write_file(bad.str(),
             "{\"name\": \"bad\", \"scene\": \"" + kScene + "\", \"vary\": [{\"parm\": 1}]}");
  CHECK(dca_study(bad.str(), store.str()) == 1);
  write_file(bad.str(), kJunk);
  CHECK(dca_study(bad.str(), store.str()) == 1);
  CHECK(read_file(store.str()) == before);
  // A text file given as the store: refused and not overwritten.
  write_file(text.str(), "run_id,theta\n1,70\n");
  CHECK(dca_study(spec.str(), text.str()) == 1);
  CHECK(read_file(text.str()) == "run_id,theta\n1,70\n");
  // A store from a newer dca: refused, its schema version and runs kept.
  {
    dca::db::Store s(store.str());
    s.database().exec("PRAGMA user_version = 99;");
  }
  CHECK(dca_study(spec.str(), store.str()) == 1);
  dca::db::Database db(store.str(), 1000, true);
  CHECK(db.user_version() == 99);
}
#endif
