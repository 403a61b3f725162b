// What a planned run will cost, before it runs (dca study --plan): its
// simulated end time, mean time step, steps and wall time.
//
// The end time is the engine's own (t_max, or the substrate's end of travel);
// a probe's steady stop can only end a run earlier. For the tube probe the
// expected stop is the earliest time its rule can fire: the settle, the
// travel to skip_travel (or the ramp), stop_min_samples samples and two
// stop_windows. The 70 tube runs of the paper's suite stopped at 1.0-2.3x
// that (median 1.28), 68 of them between it and the end of travel. The drops'
// steady rule (/steady) fired at 6.7-9.9x its earliest time (t_min) on the
// paper's calibrations: there the expected stop stays t_end, an upper bound
// (docs/results/speed.md). The time step is the CFL limits without the force term: sound at
// the substrate's speed, cfl_sound h / (c + v), and the forms' viscous limit.
// Sound sets 96-100 % of the steps of the droplets and tubes measured; the
// force limit binds in transients and where a contact-line force acts on a
// receding film (92 % of the steps at zeta 1.2, 40 mm/s), and such runs take
// up to 5x the predicted steps (docs/results/speed.md). The wall time is the
// steps times the seconds per step (the median of a few steps) at the run's
// thread count, timed once per group of runs with the same particle count,
// resolution and forces (the substrate's speed or a seed do not change a
// step's work; a force's value may).
#pragma once

#include <map>
#include <string>

#include "core/scene.hpp"

namespace dca::studies {

struct RunCost {
  double t_end = 0;          // s: when the run stops at the latest
  bool steady_stop = false;  // a probe may stop it earlier
  double t_stop = 0;         // s: the expected stop (t_end without a steady stop)
  double dt = 0;             // s: the predicted mean time step
  double steps = 0;          // t_stop / dt: the expected steps
  double steps_max = 0;      // t_end / dt
  double step_s = 0;         // wall seconds per step, timed
  double wall_s = 0;         // steps * step_s
  double wall_max_s = 0;     // steps_max * step_s
  std::string error;         // why there is no estimate (the engine refused the scene)
};

class CostModel {
 public:
  // Steps timed per group (after one untimed step); their median counts.
  static constexpr int kTimedSteps = 5;
  // Builds the scene's initial state (one force evaluation) for its limits,
  // and times kTimedSteps steps the first time its group is seen. A scene the
  // engine refuses gets no estimate (error set, the rest 0), not an exception.
  RunCost estimate(const core::Scene& scene, int threads);

 private:
  RunCost estimate_or_throw(const core::Scene& scene, int threads);
  std::map<std::string, double> step_s_;  // group key -> wall seconds per step
};

}  // namespace dca::studies
