// dca: the command-line front end, a table of verbs (cli/verbs.hpp).
#include <CLI/CLI.hpp>
#include <iostream>
#include <string>
#include <vector>

#include "cli/verbs.hpp"
#include "core/errors.hpp"
#include "studies/mpi_study.hpp"

namespace dca::cli {

void add_common(CLI::App* sub, Common& c) {
  sub->add_flag("--json", c.json_out, "print one JSON object on stdout instead of a table");
  sub->add_flag("-q,--quiet", c.quiet, "no progress on stderr");
  sub->add_option("--threads", c.threads, "OpenMP threads (0 = all)")->check(CLI::Range(0u, 1024u));
}

}  // namespace dca::cli

int main(int argc, char** argv) {
  using namespace dca::cli;
  CLI::App app{
      "dca: dynamic contact angle studies with a modified SPH model (Bao et al., "
      "arXiv:1804.02770)"};
  app.require_subcommand(1);
  // CLI11 answers the version flag before it checks for a subcommand.
  app.set_version_flag("--version", version_line(),
                       "print the engine version, physics version, git hash and build type");
  Common c;
  const std::vector<Verb> verbs = {
      add_run(app, c),           add_calibrate(app, c), add_study(app, c),  add_fit(app, c),
      add_correlations(app, c),  add_invert(app, c),    add_export(app, c), add_report(app, c),
      add_force_profile(app, c), add_params(app, c),    add_bench(app, c),  add_selftest(app, c),
      add_completion(app),       add_man(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    // Under mpirun only a study is split across the ranks; anything else would
    // run P times over.
    const int ranks = dca::studies::mpi::launched_size();
    if (ranks > 1 && !app.got_subcommand("study"))
      throw std::invalid_argument(
          "started by mpirun with " + std::to_string(ranks) +
          " ranks: only 'dca study' runs distributed; start other verbs without mpirun");
    for (const auto& v : verbs)
      if (*v.command) return v.run();
  } catch (const dca::core::SceneError& e) {
    std::cerr << "dca: scene error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "dca: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
