// Engine benchmarks (Google Benchmark). How to run and record: bench/README.md.
//
//   BM_FreeDropletStep/<side>/<threads>  one Simulation<2>::step() of the free
//       droplet (scenes/free_droplet.json) with a side x side block; 60 is the
//       paper's droplet at L0 = 25 um (3600 particles).
//   BM_NeighbourBuild/<side>             CellList<2>::build alone on a side x side
//       lattice (spacing L0 = 2.5e-5 m, radius 9 L0 = the droplet's search radius).
#include <benchmark/benchmark.h>

#include "core/version.hpp"

#include <cstring>
#include <exception>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/cell_list.hpp"
#include "core/particles.hpp"
#include "core/scene.hpp"
#include "core/scene_io/scene_json.hpp"
#include "core/simulation.hpp"

namespace {

using dca::core::Simulation;

constexpr int kWarmupSteps = 20;
constexpr double kL0 = 2.5e-5;
constexpr double kRadius = 9 * kL0;
const std::vector<int> kSides{32, 60, 100, 200};
const std::vector<int> kThreads{1, 2};

dca::core::Scene droplet_scene(int side, int threads) {
  const std::vector<std::string> overrides;  // the stored scene, unchanged
  dca::core::Scene scene =
      dca::core::load_scene(DCA_SOURCE_DIR "/scenes/free_droplet.json", overrides);
  scene.blocks.at(0).cells = {side, side, 1};
  scene.threads = static_cast<unsigned>(threads);
  return scene;
}

// A droplet simulation built and warmed up by kWarmupSteps steps, once per
// (side, threads). Google Benchmark calls a benchmark function several times
// (to find the iteration count, then once per repetition); each call copies this
// state, so the warm-up is paid once and every call starts from the same state.
const Simulation<2>& warmed_droplet(int side, int threads) {
  static std::map<std::pair<int, int>, std::unique_ptr<Simulation<2>>> cache;
  auto& slot = cache[{side, threads}];
  if (!slot) {
    auto sim = std::make_unique<Simulation<2>>(droplet_scene(side, threads));
    for (int k = 0; k < kWarmupSteps; ++k)
      if (!sim->step()) throw std::runtime_error("warm-up step failed: " + sim->failure_detail());
    slot = std::move(sim);
  }
  return *slot;
}

void BM_FreeDropletStep(benchmark::State& state) {
  const int side = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  std::unique_ptr<Simulation<2>> sim;
  try {
    sim = std::make_unique<Simulation<2>>(warmed_droplet(side, threads));
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  for (auto _ : state) {
    if (!sim->step()) {
      state.SkipWithError(("step failed: " + sim->failure_detail()).c_str());
      break;
    }
  }
  const double n = static_cast<double>(sim->particles().size());
  const double nbrs = sim->neighbours_mean();  // after the timed steps, untimed
  state.counters["particles"] = n;
  state.counters["neighbours_mean"] = nbrs;
  // Per-iteration amounts divided by the (real) time per iteration.
  state.counters["particle_steps_per_s"] =
      benchmark::Counter(n, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["pair_evals_per_s"] =
      benchmark::Counter(n * nbrs, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_NeighbourBuild(benchmark::State& state) {
  const int side = static_cast<int>(state.range(0));
  dca::core::Particles<2> p;
  for (int j = 0; j < side; ++j)
    for (int i = 0; i < side; ++i)
      p.add(dca::core::Vec<2>((i + 0.5) * kL0, (j + 0.5) * kL0), dca::core::Vec<2>::Zero(), 1.0,
            dca::core::Phase::liquid);
  dca::core::CellList<2> cells;
  // The first build sorts the row-major lattice by cell; the timed builds then
  // see already-sorted particles, as in a running simulation.
  cells.build(p, kRadius);
  for (auto _ : state) {
    cells.build(p, kRadius);
    benchmark::DoNotOptimize(p.x.data());
    benchmark::ClobberMemory();
  }
  const double n = static_cast<double>(p.size());
  state.counters["particles"] = n;
  state.counters["particles_per_s"] =
      benchmark::Counter(n, benchmark::Counter::kIsIterationInvariantRate);
}

// A MinTime() set on a benchmark overrides --benchmark_min_time, so it is set
// only when the flag is absent (then each benchmark takes a second or two).
void register_benchmarks(bool min_time_from_flag) {
  auto* step = benchmark::RegisterBenchmark("BM_FreeDropletStep", BM_FreeDropletStep);
  for (int side : kSides)
    for (int t : kThreads) step->Args({side, t});
  step->UseRealTime()->Unit(benchmark::kMillisecond);  // OpenMP threads: wall time
  if (!min_time_from_flag) step->MinTime(1.0);

  auto* build = benchmark::RegisterBenchmark("BM_NeighbourBuild", BM_NeighbourBuild);
  for (int side : kSides) build->Arg(side);
  build->UseRealTime()->Unit(benchmark::kMicrosecond);
  if (!min_time_from_flag) build->MinTime(0.5);
}

}  // namespace

int main(int argc, char** argv) {
  bool min_time_from_flag = false;
  for (int i = 1; i < argc; ++i)
    if (std::strncmp(argv[i], "--benchmark_min_time", 20) == 0) min_time_from_flag = true;
  register_benchmarks(min_time_from_flag);

  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  // Recorded in the JSON "context" so results can be traced to the code.
  benchmark::AddCustomContext("dca_git_hash", dca::core::git_hash());
  benchmark::AddCustomContext("dca_version", dca::core::version());
  benchmark::AddCustomContext("dca_build_type", dca::core::build_type());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
