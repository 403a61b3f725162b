#include "studies/cost_model.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <nlohmann/json.hpp>
#include <vector>

#include "core/scene_io/scene_json.hpp"
#include "core/simulation.hpp"
#include "studies/study_runner.hpp"

namespace dca::studies {
namespace {

// Runs of one group do the same work per step: same particles, neighbours
// (h / L0, the cut-off), precision and forces. The forces' values count too:
// a form whose value is zero is left out of the loop (eta* = 0 runs a tube
// step 2.5x faster than eta* = 0.003), which names alone would not tell.
std::string group_key(const core::Scene& s, int threads) {
  const nlohmann::json forces = core::scene_to_json(s).value("forces", nlohmann::json::object());
  return std::to_string(particle_count(s)) + "/" + std::to_string(s.resolution.h_over_L0) + "/" +
         std::to_string(s.kernel.cutoff_over_h) + "/" + std::to_string(threads) + "/" +
         std::to_string(static_cast<int>(s.numerics.pair_precision)) + "/" + forces.dump();
}

// The earliest time the tube probe's steady stop can end the run (see
// cost_model.hpp), or t_end; dt is the predicted time step (the probe samples
// every `every` steps).
double earliest_stop(const core::Scene& s, double t_end, double dt) {
  double t = t_end;
  const auto* tube = s.probe<core::TubeProbeSpec>();
  if (tube && tube->stop_stderr > 0) {
    double start = 0;  // the first stable sample
    if (s.substrate && s.substrate->speed > 0)
      start =
          s.substrate->settle + std::max(tube->skip_travel / s.substrate->speed, s.substrate->ramp);
    t = std::min(t, start + tube->stop_min_samples * tube->every * dt + 2 * tube->stop_window);
  }
  return t;
}

}  // namespace

RunCost CostModel::estimate(const core::Scene& scene, int threads) {
  try {
    return estimate_or_throw(scene, threads);
  } catch (const std::exception& e) {
    RunCost c;
    c.error = e.what();
    return c;
  }
}

RunCost CostModel::estimate_or_throw(const core::Scene& scene, int threads) {
  core::Scene s = scene;
  s.threads = std::max(1, threads);
  s.vtk.every = 0;  // timing steps must not write particle files
  core::Simulation<2> sim(s);
  RunCost c;
  c.t_end = sim.t_end();
  const auto* tube = s.probe<core::TubeProbeSpec>();
  c.steady_stop = s.steady.has_value() || (tube && tube->stop_stderr > 0);
  if (s.time.dt > 0) {
    c.dt = s.time.dt;
  } else {
    c.dt = std::min(sim.sound_dt(s.substrate ? s.substrate->speed : 0.0), sim.dt_limits().viscous);
  }
  c.t_stop = c.steady_stop ? earliest_stop(s, c.t_end, c.dt) : c.t_end;
  c.steps = std::min(std::ceil(c.t_stop / c.dt), s.time.max_steps);
  c.steps_max = std::min(std::ceil(c.t_end / c.dt), s.time.max_steps);
  const std::string key = group_key(s, threads);
  auto it = step_s_.find(key);
  if (it == step_s_.end()) {
    // The median step: one slow step (the machine is shared) must not set it.
    sim.step();  // the first step builds what later steps reuse
    std::vector<double> w;
    for (int k = 0; k < kTimedSteps; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      if (!sim.step()) break;
      w.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(w.begin(), w.end());
    it = step_s_.emplace(key, w.empty() ? 0.0 : w[w.size() / 2]).first;
  }
  c.step_s = it->second;
  c.wall_s = c.steps * c.step_s;
  c.wall_max_s = c.steps_max * c.step_s;
  return c;
}

}  // namespace dca::studies
