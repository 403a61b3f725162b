// A probe: what a run samples at its cadence, its stop rule and its summary
// keys, one class per file (core/probes/<key>.cpp), chosen by the scene's
// /probes/<key> through the registry (core/probes/registry.hpp). run() calls it
// every few dozen steps, so one virtual call per sample costs nothing.
#pragma once

#include <cmath>
#include <limits>
#include <memory>
#include <variant>

#include "core/run_result.hpp"
#include "core/scene.hpp"
#include "core/stop_rules.hpp"

namespace dca::core {

template <int Dim>
class Simulation;

template <int Dim>
class Probe {
 public:
  virtual ~Probe() = default;
  // Steps between samples (the spec's /probes/<key>/every).
  virtual long every() const = 0;
  // Appends this probe's values to s (s.t and s.step are set; run() appends
  // the values every sample shares: dt, mach, compression).
  virtual void sample(Simulation<Dim>& sim, Sample& s) = 0;
  // Its stop rule, asked after every sample but the one at t = 0.
  virtual bool steady() = 0;
  // Its summary keys, once, after a run that sampled and did not fail.
  virtual void summary(RunResult& res) = 0;
};

// A probe whose stop rule watches one signal with SteadySignal (stop_rules.hpp),
// on only where the scene has /stop/steady; the rule's window (its default
// without /stop/steady) is also what the summary averages over.
template <int Dim>
class SignalProbe : public Probe<Dim> {
 public:
  bool steady() override { return on_ && signal_.steady(); }

 protected:
  explicit SignalProbe(const Scene& scene)
      : on_(scene.steady.has_value()),
        spec_(scene.steady.value_or(with_defaults<SteadySpec>())),
        signal_(spec_) {}
  void add(double t, double value, double shape_error) { signal_.add(t, value, shape_error); }
  double window() const { return spec_.window; }  // the summary's window (s)
  // The signal over the last window before the last sample; adds window_samples.
  SteadySignal::Stats window_stats(RunResult& res) const {
    const double t1 = res.samples.back().t;
    const auto st = signal_.stats(t1 - spec_.window, t1);
    res.summary["window_samples"] = st.n;
    return st;
  }
  // The mean of a sampled key's finite values over the last window (the
  // signals oscillate).
  double window_mean(const RunResult& res, const char* key) const {
    const double t0 = res.samples.back().t - spec_.window;
    double s = 0;
    int n = 0;
    for (const auto& smp : res.samples) {
      const double v = smp.get(key);
      if (smp.t > t0 && std::isfinite(v)) s += v, ++n;
    }
    return n ? s / n : std::numeric_limits<double>::quiet_NaN();
  }

 private:
  bool on_;
  SteadySpec spec_;
  SteadySignal signal_;
};

// The scene's probe, or none.
template <int Dim>
std::unique_ptr<Probe<Dim>> make_probe(const Scene& scene) {
  if (!scene.probe_spec) return nullptr;
  return std::visit([&](const auto& spec) { return make_probe<Dim>(scene, spec); },
                    *scene.probe_spec);
}

}  // namespace dca::core
