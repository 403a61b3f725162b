// The dca verbs, one file each. Each file's add_* function registers its verb
// (subcommand and flags) and returns what runs it; main.cpp lists them. A verb
// parses its flags, calls studies/ (or core/), and prints: a short table, or
// with --json one JSON object on stdout; progress goes to stderr.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

#include "db/store.hpp"

namespace dca::cli {

// The flags every verb takes.
struct Common {
  bool json_out = false, quiet = false;
  unsigned threads = 0;
};
void add_common(CLI::App* sub, Common& c);

struct Verb {
  CLI::App* command;
  std::function<int()> run;  // once the command line is parsed, if `command` was given
};

Verb add_run(CLI::App& app, Common& c);
Verb add_calibrate(CLI::App& app, Common& c);
Verb add_study(CLI::App& app, Common& c);
Verb add_fit(CLI::App& app, Common& c);
Verb add_correlations(CLI::App& app, Common& c);
Verb add_invert(CLI::App& app, Common& c);
Verb add_export(CLI::App& app, Common& c);
Verb add_report(CLI::App& app, Common& c);
Verb add_force_profile(CLI::App& app, Common& c);
Verb add_params(CLI::App& app, Common& c);
Verb add_bench(CLI::App& app, Common& c);
Verb add_selftest(CLI::App& app, Common& c);
// completion and man walk `app` when they run, so they see every verb and flag
// registered before or after them.
Verb add_completion(CLI::App& app);
Verb add_man(CLI::App& app);

// What dca --version prints: engine version, physics version, git hash, build
// type, on one line.
std::string version_line();

using db::open_store;  // the store a verb writes (db/store.hpp)

// gamma at alpha1, interpolated between the points of a surface-tension
// calibration's --out JSON; throws std::invalid_argument outside their range.
double gamma_from_calibration(const std::string& path, double alpha1);

}  // namespace dca::cli
