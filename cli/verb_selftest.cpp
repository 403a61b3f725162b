// dca selftest --hard: the stability suite of studies/stability_suite.cpp, a
// table of outcomes (or --json rows), exit 0 when every case met its
// expectation.
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/verbs.hpp"
#include "studies/stability_suite.hpp"

using nlohmann::json;

namespace dca::cli {
namespace {

struct SelftestArgs {
  bool hard = false, list = false, quick = false;
  std::vector<std::string> cases;
  double time_scale = 1.0;
  std::string scenes_dir;
};

int cmd_selftest(const SelftestArgs& a, const Common& c) {
  if (!a.hard && !a.list)
    throw std::invalid_argument(
        "selftest: give --hard (the stability suite; the smoke tests of "
        "every scene run in ctest)");
  if (!(a.time_scale > 0) || a.time_scale > 100)
    throw std::invalid_argument("--time-scale: allowed (0, 100]");
  studies::HardOptions opt;
  opt.scenes_dir = a.scenes_dir.empty() ? std::string(DCA_SOURCE_DIR) + "/scenes" : a.scenes_dir;
  opt.only = a.cases;
  opt.time_scale = a.time_scale;
  opt.quick = a.quick;
  opt.threads = c.threads;
  if (a.list) {
    for (const auto& hc : studies::hard_cases())
      std::printf("%-40s %-22s %-6s %s\n", hc.name.c_str(), studies::to_string(hc.expect),
                  hc.quick ? "quick" : "", hc.what.c_str());
    return 0;
  }
  const auto outcomes =
      studies::run_hard_cases(opt, [&](const studies::HardCase& hc, std::size_t i, std::size_t n) {
        if (!c.quiet)
          std::fprintf(stderr, "[selftest] %zu/%zu %s: %s\n", i + 1, n, hc.name.c_str(),
                       hc.what.c_str());
      });
  std::size_t failed = 0;
  json rows = json::array();
  for (const auto& o : outcomes) {
    failed += !o.ok;
    rows.push_back(studies::to_json(o));
  }
  if (c.json_out) {
    std::cout << json{{"cases", rows}, {"failed", failed}, {"total", outcomes.size()}}.dump(2)
              << "\n";
  } else {
    std::printf("%-38s %-6s %-22s %-10s %-14s %7s %7s  %s\n", "case", "ok", "expect", "outcome",
                "termination", "steps", "wall_s", "measured / detail");
    for (const auto& o : outcomes) {
      std::string note = o.measured;
      if (!o.detail.empty()) note += (note.empty() ? "" : "; ") + o.detail;
      for (const auto& w : o.warnings) note += (note.empty() ? "" : "; ") + ("warning: " + w);
      const std::string expect = o.expect.substr(0, o.expect.find(':'));
      std::printf("%-38s %-6s %-22s %-10s %-14s %7ld %7.1f  %s\n", o.name.c_str(),
                  o.ok ? "yes" : "NO", expect.c_str(), o.outcome.c_str(), o.termination.c_str(),
                  o.steps, o.wall_s, note.c_str());
    }
    std::printf("%zu of %zu cases met their expectation\n", outcomes.size() - failed,
                outcomes.size());
  }
  return failed ? 2 : 0;
}

}  // namespace

Verb add_selftest(CLI::App& app, Common& c) {
  auto a = std::make_shared<SelftestArgs>();
  auto* self = app.add_subcommand(
      "selftest", "the hard-case stability suite: edge-of-range scenes held to expectations");
  self->add_flag("--hard", a->hard, "run the stability suite (short time limits, a few minutes)");
  self->add_flag("--list", a->list, "list the cases and their expectations");
  self->add_flag("--quick", a->quick,
                 "only the cases marked quick (seconds each; what ctest runs)");
  self->add_option("--case", a->cases, "run only these cases (repeatable)");
  self->add_option("--time-scale", a->time_scale, "multiply each case's simulated time")
      ->capture_default_str();
  self->add_option("--scenes", a->scenes_dir, "folder of the scene files (default: the source's)")
      ->check(CLI::ExistingDirectory);
  add_common(self, c);
  return {self, [a, &c] { return cmd_selftest(*a, c); }};
}

}  // namespace dca::cli
