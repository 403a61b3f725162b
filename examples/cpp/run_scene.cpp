// Runs one scene file with the dca engine and prints what its probe measured:
// the smallest program that embeds dca (examples/cpp/CMakeLists.txt).
//   run_scene SCENE.json [key.path=value ...]
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "core/scene_io/scene_json.hpp"
#include "core/simulation.hpp"
#include "core/version.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s SCENE.json [key.path=value ...]\n", argv[0]);
    return 1;
  }
  try {
    const std::vector<std::string> overrides(argv + 2, argv + argc);
    const dca::core::Scene scene = dca::core::load_scene(argv[1], overrides);
    dca::core::Simulation<2> sim(scene);
    const dca::core::RunResult r = sim.run();
    std::printf("dca %s (%s): scene %s, %s after %ld steps, %zu particles\n", dca::core::version(),
                dca::core::git_hash(), scene.name.c_str(), dca::core::to_string(r.reason), r.steps,
                r.particles);
    for (const auto& [key, value] : r.summary) std::printf("%-22s %.17g\n", key.c_str(), value);
    return dca::core::is_failure(r.reason) ? 2 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "run_scene: %s\n", e.what());
    return 1;
  }
}
