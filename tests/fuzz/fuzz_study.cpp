// libFuzzer target: the study-spec parser and the planner. The input is read as
// JSON (parse errors are expected) and given to parse_study_spec, which may
// throw SpecError only; a spec it accepts whose plan has at most kMaxPlan runs
// is planned without a store (plan_study: overrides, parse_scene and the run
// hash per point), which may throw SpecError only.
//
// The spec's scene path is resolved against base_dir as dca study does. The
// fuzzer gets a private copy of the repo's scenes/ plus a few malformed scene
// files, laid out as <tmp>/studies/presets (base_dir) and <tmp>/scenes, so the
// presets' "../../scenes/..." paths resolve. A spec whose scene path leaves
// <tmp> is skipped: reading /dev/zero or /dev/stdin hangs any reader and says
// nothing about the parser.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "studies/planner.hpp"
#include "studies/study_spec.hpp"
#include "tests/fuzz/fuzz_common.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr std::size_t kMaxPlan = 32;

fs::path g_root, g_base;

void write_file(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary);
  f << text;
}

void remove_root() {
  std::error_code ec;
  fs::remove_all(g_root, ec);
}

// The scene path as parse_study_spec resolves it lies inside the private tree.
bool scene_path_allowed(const json& j) {
  if (!j.is_object() || !j.contains("scene") || !j["scene"].is_string()) return true;
  fs::path p = j["scene"].get<std::string>();
  if (p.is_relative()) p = g_base / p;
  const std::string s = p.lexically_normal().string();
  const std::string root = g_root.string() + "/";
  return s.compare(0, root.size(), root) == 0;
}

// The runs the plan would have, saturated at kMaxPlan + 1.
std::size_t plan_size(const dca::studies::StudySpec& s) {
  std::size_t n = static_cast<std::size_t>(s.repeats);
  for (const auto& ax : s.vary) {
    n *= ax.values.size();
    if (n > kMaxPlan) return kMaxPlan + 1;
  }
  return n;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* tmp = std::getenv("TMPDIR");
  std::string templ = std::string(tmp && *tmp ? tmp : "/tmp") + "/dca_fuzz_study_XXXXXX";
  if (!mkdtemp(templ.data())) dca::fuzz::finding("init", "cannot create a temporary folder");
  g_root = fs::canonical(templ);
  g_base = g_root / "studies" / "presets";
  fs::create_directories(g_base);
  fs::create_directories(g_root / "scenes");
  for (const auto& e : fs::directory_iterator(fs::path(DCA_SOURCE_DIR) / "scenes"))
    if (e.path().extension() == ".json")
      fs::copy_file(e.path(), g_root / "scenes" / e.path().filename());
  write_file(g_root / "scenes" / "empty.json", "");
  write_file(g_root / "scenes" / "blank.json", " \n\t");
  write_file(g_root / "scenes" / "array.json", "[1, 2]");
  write_file(g_root / "scenes" / "broken.json", "{\"name\": ");
  write_file(
      g_root / "scenes" / "tiny.json",
      R"({"name": "tiny", "forces": {"pressure": {}}, "geometry": {"blocks": [{"cells": [2, 2]}]}})");
  std::atexit(remove_root);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception&) {
    return 0;  // not JSON: load_study_spec reports it before parse_study_spec
  }
  if (!scene_path_allowed(j)) return 0;
  dca::fuzz::expect_only_documented("parse_study_spec / plan_study", [&] {
    try {
      const auto spec = dca::studies::parse_study_spec(j, g_base.string(), "fuzz spec");
      if (plan_size(spec) > kMaxPlan) return;
      const auto plan = dca::studies::plan_study(spec, nullptr);
      if (plan.runs.size() != plan_size(spec))
        dca::fuzz::finding("plan_study", std::to_string(plan.runs.size()) + " runs, expected " +
                                             std::to_string(plan_size(spec)));
    } catch (const dca::studies::SpecError&) {
    }
  });
  return 0;
}
