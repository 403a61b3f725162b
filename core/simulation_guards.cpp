// The stability guards of a run (core/scene.hpp, StabilitySpec): the extremes
// each step and the diagnosed stops, density_error and dt_collapsed.
#include <cstdio>
#include <string>

#include "core/simulation.hpp"

namespace dca::core {

template <int Dim>
std::string Simulation<Dim>::state_text() const {
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "step %ld, t = %.4g s, dt = %.3g s, V_max = %.3g m/s (V_max/c = %.3g), a_max = "
                "%.3g m/s^2",
                steps_, t_, dt_, v_max_, v_max_ / eos_.c, a_max_);
  return buf;
}

template <int Dim>
void Simulation<Dim>::measure_extremes() {
  mach_now_ = v_max_ / eos_.c;
  compression_now_ = 0;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    if (p_.phase[i] != Phase::liquid) continue;
    const double r = p_.rho[i] / eos_.rho0 - 1.0;
    if (r > compression_now_) compression_now_ = r, most_compressed_ = i;
  }
  max_mach_ = std::max(max_mach_, mach_now_);
  max_compression_ = std::max(max_compression_, compression_now_);
}

// After a step: track the extremes and stop on a diagnosed breakdown (scene.hpp,
// StabilitySpec). Warnings are given once per run.
template <int Dim>
bool Simulation<Dim>::check_guards(Termination& why, std::string& detail) {
  const StabilitySpec& g = scene_.stability;
  const bool adaptive = !(scene_.time.dt > 0);
  dt_max_ = std::max(dt_max_, dt_);
  dt_min_ = std::min(dt_min_, dt_);
  measure_extremes();
  const double comp = compression_now_;
  const std::size_t worst = most_compressed_;
  char buf[256];
  if (!adaptive && !dt_warned_) {
    const TimeStepLimits lim = dt_limits();
    if (dt_ > lim.min() * (1 + 1e-9)) {
      dt_warned_ = true;
      std::snprintf(buf, sizeof buf,
                    "fixed dt = %.4g s exceeds the CFL limit %.4g s from step %ld (sound %.4g, "
                    "force %.4g, viscous %.4g)",
                    dt_, lim.min(), steps_, lim.sound, lim.force, lim.viscous);
      warnings_.push_back(buf);
    }
  }
  if (comp > g.max_compression) {
    why = Termination::density_error;
    std::snprintf(buf, sizeof buf,
                  "liquid particle %u compressed to rho/rho0 - 1 = %.3g > %.3g (stability/"
                  "max_compression) at ",
                  static_cast<unsigned>(p_.id[worst]), comp, g.max_compression);
    detail = std::string(buf) + state_text();
    return false;
  }
  if (adaptive && g.min_dt_ratio > 0 && dt_ < g.min_dt_ratio * dt_max_) {
    why = Termination::dt_collapsed;
    std::snprintf(buf, sizeof buf,
                  "adaptive dt fell to %.3g of the run's largest dt %.3g s (stability/min_dt_ratio "
                  "%.3g) at ",
                  dt_ / dt_max_, dt_max_, g.min_dt_ratio);
    detail = std::string(buf) + state_text();
    return false;
  }
  return true;
}

template std::string Simulation<2>::state_text() const;
template void Simulation<2>::measure_extremes();
template bool Simulation<2>::check_guards(Termination&, std::string&);

}  // namespace dca::core
