// The sessile-droplet probe (docs/model.md scene 2): samples measure_sessile
// (sessile_probe.hpp), the angle and fitted circle on each side; its stop rule
// watches the mean angle of the sides that were measured; its summary is
// theta_s (mean and spread over the last window) and each side's means there.
#include "core/probes/sessile.hpp"

#include <cmath>
#include <limits>

#include "core/probes/probe.hpp"
#include "core/simulation.hpp"

namespace dca::core {
namespace {

template <int Dim>
class SessileProbe final : public SignalProbe<Dim> {
 public:
  SessileProbe(const Scene& scene, const SessileProbeSpec& spec)
      : SignalProbe<Dim>(scene), spec_(spec) {}
  long every() const override { return static_cast<long>(spec_.every); }

  void sample(Simulation<Dim>& sim, Sample& s) override {
    const SessileMeasurement m = sim.measure_sessile();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    s.values = {{"theta_left", m.left.ok ? m.left.theta_deg : nan},
                {"theta_right", m.right.ok ? m.right.theta_deg : nan},
                {"theta_mean", m.theta_mean},
                {"theta_macro", m.macro.ok ? m.macro.theta_deg : nan},
                {"theta_cap", m.theta_cap},
                {"rms_macro", m.macro.ok ? m.macro.rms : nan},
                {"circle_x_macro", m.macro.ok ? m.macro.circle_x : nan},
                {"circle_y_macro", m.macro.ok ? m.macro.circle_y : nan},
                {"circle_r_macro", m.macro.ok ? m.macro.circle_r : nan},
                {"n_macro", static_cast<double>(m.macro.n)},
                {"height", m.height},
                {"area", m.area},
                {"rms_left", m.left.ok ? m.left.rms : nan},
                {"rms_right", m.right.ok ? m.right.rms : nan},
                {"x_contact_left", m.left.ok ? m.left.x_contact : nan},
                {"x_contact_right", m.right.ok ? m.right.x_contact : nan},
                {"circle_x_left", m.left.ok ? m.left.circle_x : nan},
                {"circle_y_left", m.left.ok ? m.left.circle_y : nan},
                {"circle_r_left", m.left.ok ? m.left.circle_r : nan},
                {"circle_x_right", m.right.ok ? m.right.circle_x : nan},
                {"circle_y_right", m.right.ok ? m.right.circle_y : nan},
                {"circle_r_right", m.right.ok ? m.right.circle_r : nan},
                {"foot_left", m.left.foot},
                {"foot_right", m.right.foot},
                {"n_left", static_cast<double>(m.left.n)},
                {"n_right", static_cast<double>(m.right.n)},
                {"y_wall", m.y_wall},
                {"kinetic_energy", m.kinetic_energy},
                {"v_rms", m.v_rms}};
    // A failed fit adds nothing: the steady test needs measured angles.
    if (m.macro.ok) this->add(s.t, m.macro.theta_deg, 0.0);
  }

  // theta_s is the macroscopic angle; theta_local the near-wall fits' mean.
  void summary(RunResult& res) override {
    const auto st = this->window_stats(res);
    for (const char* k :
         {"theta_left", "theta_right", "rms_left", "rms_right", "x_contact_left", "x_contact_right",
          "foot_left", "foot_right", "theta_cap", "rms_macro", "height", "area"})
      res.summary[k] = this->window_mean(res, k);
    res.summary["theta_local"] = this->window_mean(res, "theta_mean");
    res.summary["theta_s"] = st.n ? st.mean : std::numeric_limits<double>::quiet_NaN();
    res.summary["theta_std"] = st.std;
  }

 private:
  SessileProbeSpec spec_;
};

}  // namespace

template <int Dim>
std::unique_ptr<Probe<Dim>> make_probe(const Scene& scene, const SessileProbeSpec& spec) {
  return std::make_unique<SessileProbe<Dim>>(scene, spec);
}
template std::unique_ptr<Probe<2>> make_probe<2>(const Scene&, const SessileProbeSpec&);

}  // namespace dca::core
