// The free-droplet probe (docs/model.md scene 1): samples measure_droplet
// (droplet_probe.hpp); its stop rule watches gamma with the shape error; its
// summary is gamma (mean and spread over the last window), the window's
// largest shape error, and the radius, bulk pressure and density there.
#include "core/probes/droplet.hpp"

#include "core/probes/probe.hpp"
#include "core/simulation.hpp"

namespace dca::core {
namespace {

template <int Dim>
class DropletProbe final : public SignalProbe<Dim> {
 public:
  DropletProbe(const Scene& scene, const DropletProbeSpec& spec)
      : SignalProbe<Dim>(scene), spec_(spec) {}
  long every() const override { return static_cast<long>(spec_.every); }

  void sample(Simulation<Dim>& sim, Sample& s) override {
    const DropletMeasurement d = sim.measure_droplet();
    s.values = {{"gamma", d.gamma},
                {"radius", d.radius},
                {"pressure_bulk", d.pressure_bulk},
                {"pressure_eos_bulk", d.pressure_eos_bulk},
                {"pressure_virial_bulk", d.pressure_virial_bulk},
                {"rho_bulk", d.rho_bulk},
                {"shape_error", d.shape_error},
                {"kinetic_energy", d.kinetic_energy},
                {"v_rms", d.v_rms}};
    this->add(s.t, d.gamma, d.shape_error);
  }

  void summary(RunResult& res) override {
    const auto st = this->window_stats(res);
    res.summary["gamma"] = st.mean;
    res.summary["gamma_std"] = st.std;
    res.summary["shape_error"] = st.shape_max;
    for (const char* k : {"radius", "pressure_bulk", "rho_bulk"})
      res.summary[k] = this->window_mean(res, k);
  }

 private:
  DropletProbeSpec spec_;
};

}  // namespace

template <int Dim>
std::unique_ptr<Probe<Dim>> make_probe(const Scene& scene, const DropletProbeSpec& spec) {
  return std::make_unique<DropletProbe<Dim>>(scene, spec);
}
template std::unique_ptr<Probe<2>> make_probe<2>(const Scene&, const DropletProbeSpec&);

}  // namespace dca::core
