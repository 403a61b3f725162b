// The slip-channel probe (docs/model.md "Analytic checks"): samples measure_slip
// (slip_probe.hpp), the linear profile's slip length on each wall; its stop
// rule watches the mean slip length; its summary is that length (mean and
// spread over the last window) and the profile's means there.
#include "core/probes/slip.hpp"

#include <limits>
#include <utility>
#include <vector>

#include "core/probes/probe.hpp"
#include "core/simulation.hpp"

namespace dca::core {
namespace {

template <int Dim>
class SlipProbe final : public SignalProbe<Dim> {
 public:
  SlipProbe(const Scene& scene, const SlipProbeSpec& spec) : SignalProbe<Dim>(scene), spec_(spec) {}
  long every() const override { return static_cast<long>(spec_.every); }

  void sample(Simulation<Dim>& sim, Sample& s) override {
    const SlipMeasurement m = sim.measure_slip();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    s.values = {
        {"slip_mean", m.ok ? m.slip_mean : nan}, {"slip_bottom", m.ok ? m.slip_bottom : nan},
        {"slip_top", m.ok ? m.slip_top : nan},   {"shear_rate", m.ok ? m.shear_rate : nan},
        {"u_mid", m.ok ? m.u_mid : nan},         {"u_first_bottom", m.u_first_bottom},
        {"u_first_top", m.u_first_top},          {"n", static_cast<double>(m.n)}};
    if (m.ok) this->add(s.t, m.slip_mean, 0.0);
    if (spec_.pooled != 0) {
      const auto w = sim.slip_walls();
      if (w) {
        pooled_.push_back({s.t, slip_sums(sim.particles(), spec_, sim.scene().resolution.L0, *w)});
        walls_ = *w;
      }
    }
  }

  void summary(RunResult& res) override {
    const auto st = this->window_stats(res);
    res.summary["slip_length_measured"] = st.n ? st.mean : std::numeric_limits<double>::quiet_NaN();
    res.summary["slip_length_std"] = st.std;
    for (const char* k : {"slip_bottom", "slip_top", "shear_rate", "u_first_bottom", "u_first_top"})
      res.summary[k] = this->window_mean(res, k);
    if (spec_.pooled != 0) pooled_summary(res);
  }

 private:
  // The fit of the profile pooled over the summary's window.
  void pooled_summary(RunResult& res) const {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    SlipSums total;
    const double t0 = res.samples.back().t - this->window();
    for (const auto& [t, sums] : pooled_)
      if (t > t0) total += sums;
    const SlipMeasurement m = fit_slip_sums(total, spec_, walls_);
    res.summary["slip_length_pooled"] = m.ok ? m.slip_mean : nan;
    res.summary["slip_bottom_pooled"] = m.ok ? m.slip_bottom : nan;
    res.summary["slip_top_pooled"] = m.ok ? m.slip_top : nan;
    res.summary["shear_rate_pooled"] = m.ok ? m.shear_rate : nan;
  }

  SlipProbeSpec spec_;
  std::vector<std::pair<double, SlipSums>> pooled_;  // (t, sums) of each sample
  SlipWalls walls_{};
};

}  // namespace

template <int Dim>
std::unique_ptr<Probe<Dim>> make_probe(const Scene& scene, const SlipProbeSpec& spec) {
  return std::make_unique<SlipProbe<Dim>>(scene, spec);
}
template std::unique_ptr<Probe<2>> make_probe<2>(const Scene&, const SlipProbeSpec&);

}  // namespace dca::core
