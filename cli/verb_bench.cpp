// dca bench: whole-step throughput of the engine on the free droplet and the
// capillary tube at the paper's settings, over particle counts and threads.
// Medians of repeated timings; bench/README.md says how to record the results.
#include <omp.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

#include "cli/verbs.hpp"
#include "core/scene_io/scene_json.hpp"
#include "core/simulation.hpp"
#include "core/version.hpp"

using dca::core::Scene;
using dca::core::Simulation;
using nlohmann::json;

namespace dca::cli {
namespace {

using Clock = std::chrono::steady_clock;

struct BenchOptions {
  std::string scene = "all";  // droplet, tube or all
  std::vector<double> sizes{1e3, 1e4, 1e5, 1e6};
  std::vector<unsigned> threads{1, 2};
  int repeats = 5;
  double min_time = 0.3;  // seconds of steps per timing
  std::string precision = "double";
  int cells_per_radius = 2;
  std::string out;                // JSON file with the machine and build beside the rows
  std::vector<std::string> sets;  // scene overrides (key.path=value), as dca run's --set
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Resident memory of this process now (bytes), from /proc/self/statm.
double resident_bytes() {
  std::ifstream f("/proc/self/statm");
  double size = 0, resident = 0;
  f >> size >> resident;
  return resident * static_cast<double>(sysconf(_SC_PAGESIZE));
}

// The scene at about `target` particles. The droplet is a square block of
// side sqrt(N); the tube keeps its geometry and refines L0 by an integer
// factor k (N grows as its square, so its sizes are 7136 x k^2) with the pair
// force's strengths divided by k.
Scene sized_scene(const std::string& which, double target, const std::vector<std::string>& sets) {
  const std::string dir = std::string(DCA_SOURCE_DIR) + "/scenes/";
  if (which == "droplet") {
    Scene s = core::load_scene(dir + "free_droplet.json", sets);
    const int side = std::max(4, static_cast<int>(std::lround(std::sqrt(target))));
    s.blocks.at(0).cells = {side, side, 1};
    return s;
  }
  if (which == "tube" || which == "tube_friction") {
    // At rest for the whole benchmark: a step costs the same moving or not.
    std::vector<std::string> over{"substrate.settle=100"};
    over.insert(over.end(), sets.begin(), sets.end());
    Scene s = core::load_scene(
        dir + (which == "tube" ? "capillary_tube.json" : "capillary_tube_friction.json"), over);
    const double n0 = 7136;
    const int k = std::max(1, static_cast<int>(std::lround(std::sqrt(target / n0))));
    s.resolution.L0 /= k;
    // The pair force's gamma scales as alpha / L0 (mean field: n^2 alpha times
    // the law's r^3 moment, n = 1/L0^2), so alpha / k keeps the liquid's gamma
    // and the walls' wetting; at a fixed alpha the accelerations grow as k^3
    // and the tube at k = 4 (1.1e5 particles) blows up within three steps.
    if (s.forces.pair_force) {
      s.forces.pair_force->strengths.alpha1 /= k;
      s.forces.pair_force->strengths.alpha2 /= k;
    }
    for (auto& b : s.blocks)
      for (int d = 0; d < 2; ++d) b.cells[d] *= k;
    return s;
  }
  throw std::invalid_argument("--scene: unknown '" + which +
                              "'; allowed: droplet, tube, tube_friction, all");
}

// CPU model and count, from /proc/cpuinfo.
std::string machine_description() {
  std::ifstream f("/proc/cpuinfo");
  std::string line, model = "unknown CPU";
  int cpus = 0;
  while (std::getline(f, line)) {
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      ++cpus;
    }
  }
  return model + ", " + std::to_string(cpus) + " logical CPUs";
}

}  // namespace

int cmd_bench(const BenchOptions& o, const Common& c) {
  if (o.repeats < 1 || o.repeats > 1000)
    throw std::invalid_argument("--repeats: allowed [1, 1000]");
  if (!(o.min_time > 0 && o.min_time <= 600))
    throw std::invalid_argument("--min-time: allowed (0, 600] s");
  for (double n : o.sizes)
    if (!(n >= 10 && n <= 1e7)) throw std::invalid_argument("--sizes: each allowed [10, 1e7]");
  for (unsigned t : o.threads)
    if (t < 1 || t > 1024) throw std::invalid_argument("--threads-list: each allowed [1, 1024]");
  if (o.precision != "double" && o.precision != "float")
    throw std::invalid_argument("--precision: allowed double, float");
  if (o.cells_per_radius != 1 && o.cells_per_radius != 2)
    throw std::invalid_argument("--cells-per-radius: allowed 1, 2");
  std::vector<std::string> scenes = {o.scene};
  if (o.scene == "all") scenes = {"droplet", "tube"};

  json rows = json::array();
  std::set<std::string> seen;
  if (!c.json_out)
    std::printf("%-13s %9s %3s %7s %11s %11s %8s %8s | %s\n", "scene", "N", "thr", "nbrs",
                "psteps/s", "pairs/s", "B/part", "RSS B/p",
                "ms/step: neighbours density forces integration probes contact_lines");
  for (const auto& which : scenes)
    for (double target : o.sizes) {
      // Two targets that round to the same scene (the tube's integer
      // refinement) are measured once.
      const Scene base = sized_scene(which, target, o.sets);
      if (!seen.insert(core::scene_to_json(base).dump()).second) continue;
      for (unsigned threads : o.threads) {
        Scene s = base;
        s.threads = threads;
        s.numerics.pair_precision =
            o.precision == "float" ? core::Precision::float_ : core::Precision::double_;
        s.numerics.cells_per_radius = o.cells_per_radius;
        const double rss0 = resident_bytes();
        Simulation<2> sim(s);
        const double n = static_cast<double>(sim.particles().size());
        if (!c.quiet)
          std::fprintf(stderr, "bench: %s N = %.0f, %u thread(s) ...\n", which.c_str(), n, threads);
        // Warm-up: first-touch of the arrays, and the step count per timing.
        auto t0 = Clock::now();
        for (int k = 0; k < 2; ++k)
          if (!sim.step()) throw std::runtime_error("warm-up step failed: " + sim.failure_detail());
        const double warm = std::chrono::duration<double>(Clock::now() - t0).count() / 2;
        const int steps = std::max(1, static_cast<int>(std::ceil(o.min_time / warm)));
        std::vector<double> per_step, nb, de, fo, in, cl;
        for (int r = 0; r < o.repeats; ++r) {
          sim.phase_times() = {};
          t0 = Clock::now();
          for (int k = 0; k < steps; ++k)
            if (!sim.step()) throw std::runtime_error("step failed: " + sim.failure_detail());
          per_step.push_back(std::chrono::duration<double>(Clock::now() - t0).count() / steps);
          const auto& pt = sim.phase_times();
          nb.push_back(pt.neighbours / steps), de.push_back(pt.density / steps);
          fo.push_back(pt.forces / steps), in.push_back(pt.integration / steps);
          cl.push_back(pt.contact_lines / steps);
        }
        // One probe evaluation, spread over the scene's sampling cadence.
        t0 = Clock::now();
        double every = 20;
        if (which == "droplet") {
          sim.measure_droplet();
          if (const auto* d = s.probe<core::DropletProbeSpec>()) every = d->every;
        } else {
          sim.measure_tube();
          if (const auto* t = s.probe<core::TubeProbeSpec>()) every = t->every;
        }
        const double probe = std::chrono::duration<double>(Clock::now() - t0).count() / every;
        const double rss = resident_bytes() - rss0;
        const double t_step = median(per_step);
        const double nbrs = sim.neighbours_mean();
        json row = {{"scene", which},
                    {"set", o.sets},
                    {"particles", n},
                    {"threads", threads},
                    {"precision", o.precision},
                    {"cells_per_radius", o.cells_per_radius},
                    {"neighbours_mean", nbrs},
                    {"steps_timed", steps},
                    {"repeats", o.repeats},
                    {"step_s_median", t_step},
                    {"particle_steps_per_s", n / t_step},
                    {"pair_evals_per_s", n * nbrs / t_step},
                    {"bytes_per_particle", static_cast<double>(sim.bytes()) / n},
                    {"rss_bytes_per_particle", rss / n},
                    {"phase_s",
                     {{"neighbours", median(nb)},
                      {"density", median(de)},
                      {"forces", median(fo)},
                      {"integration", median(in)},
                      {"probes", probe},
                      {"contact_lines", median(cl)}}}};
        rows.push_back(row);
        if (!c.json_out) {
          std::printf(
              "%-13s %9.0f %3u %7.1f %11.4g %11.4g %8.0f %8.0f | %.3g %.3g %.3g %.3g %.3g %.3g\n",
              which.c_str(), n, threads, nbrs, n / t_step, n * nbrs / t_step,
              static_cast<double>(sim.bytes()) / n, rss / n, 1e3 * median(nb), 1e3 * median(de),
              1e3 * median(fo), 1e3 * median(in), 1e3 * probe, 1e3 * median(cl));
          std::fflush(stdout);
        }
      }
    }
  if (!o.out.empty()) {
    json doc = {{"machine", machine_description()},
                {"dca_version", core::version()},
                {"git", core::git_hash()},
                {"build_type", core::build_type()},
                {"omp_max_threads", omp_get_max_threads()},
                {"results", rows}};
    std::ofstream f(o.out);
    if (!f) throw std::runtime_error("cannot write " + o.out);
    f << doc.dump(1) << "\n";
  }
  if (c.json_out) std::cout << rows.dump(1) << "\n";
  return 0;
}

Verb add_bench(CLI::App& app, Common& c) {
  auto o = std::make_shared<BenchOptions>();
  auto* bench = app.add_subcommand(
      "bench", "time whole steps of the engine (droplet, tube) over particle counts and threads");
  bench
      ->add_option("--scene", o->scene,
                   "droplet, tube (the paper's), tube_friction (the friction configuration's) or "
                   "all (droplet and tube)")
      ->capture_default_str();
  bench->add_option("--set", o->sets, "scene override key.path=value (repeatable), as dca run's");
  bench->add_option("--sizes", o->sizes, "target particle counts")
      ->delimiter(',')
      ->capture_default_str();
  bench->add_option("--threads-list", o->threads, "thread counts")
      ->delimiter(',')
      ->capture_default_str();
  bench->add_option("--repeats", o->repeats, "timings per point (the median is reported)")
      ->capture_default_str();
  bench->add_option("--min-time", o->min_time, "seconds of steps in one timing")
      ->capture_default_str();
  bench->add_option("--precision", o->precision, "pair loops in double or float")
      ->capture_default_str();
  bench->add_option("--cells-per-radius", o->cells_per_radius, "neighbour cells per radius (1, 2)")
      ->capture_default_str();
  bench->add_option("--out", o->out, "also write the rows, machine and build to this JSON file");
  add_common(bench, c);
  return {bench, [o, &c] { return cmd_bench(*o, c); }};
}

}  // namespace dca::cli
