// The run loop: steps, VTK frames, the probe at its cadence and its stop rule,
// progress, guards (in step()), then the summary keys every run shares.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "core/probes/probe.hpp"
#include "core/simulation.hpp"
#include "core/vtk_writer.hpp"

namespace dca::core {

template <int Dim>
RunResult Simulation<Dim>::run(const ProgressFn& progress) {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  auto wall = [&] { return std::chrono::duration<double>(clock::now() - start).count(); };

  RunResult res;
  res.particles = p_.size();
  res.neighbours_mean = neighbours_mean();
  // The scene's probe (core/probes/registry.hpp): its cadence, stop rule and summary.
  const std::unique_ptr<Probe<Dim>> probe = make_probe<Dim>(scene_);
  const long probe_every = probe ? probe->every() : 0;
  const double t_stop = t_end();

  std::vector<std::pair<std::string, double>> frames;
  double next_frame = 0;
  auto frame = [&] {
    if (scene_.vtk.every <= 0 || t_ + 1e-15 < next_frame) return;
    std::filesystem::create_directories(scene_.vtk.dir);
    char name[96];
    std::snprintf(name, sizeof name, "%s_%06zu.vtk", scene_.name.c_str(), frames.size());
    write_vtk((std::filesystem::path(scene_.vtk.dir) / name).string());
    frames.emplace_back(name, t_);
    write_vtk_series(
        (std::filesystem::path(scene_.vtk.dir) / (scene_.name + ".vtk.series")).string(), frames);
    next_frame += scene_.vtk.every;
  };
  auto sample = [&] {
    Sample s{t_, steps_, {}};
    probe->sample(*this, s);
    s.values.insert(s.values.end(),
                    {{"dt", dt_}, {"mach", mach_now_}, {"compression", compression_now_}});
    res.samples.push_back(std::move(s));
  };

  frame();
  if (probe_every) sample();
  double last_report = 0;
  res.reason = Termination::time_limit;
  while (true) {
    if (t_ >= t_stop) {
      res.reason = Termination::time_limit;
      break;
    }
    if (steps_ >= static_cast<long>(scene_.time.max_steps)) {
      res.reason = Termination::step_limit;
      break;
    }
    if (!step()) {
      res.reason = fail_reason_;
      res.detail = fail_detail_;
      break;
    }
    frame();
    if (probe_every && steps_ % probe_every == 0) {
      sample();
      if (probe->steady()) {
        res.reason = Termination::steady;
        break;
      }
    }
    if (progress && (steps_ % 16 == 0)) {
      const double w = wall();
      if (w - last_report >= 0.5) {
        last_report = w;
        progress({steps_, t_, t_stop, w, steps_ / std::max(w, 1e-9)});
      }
    }
  }
  res.steps = steps_;
  res.t = t_;
  res.wall_s = wall();
  if (progress) progress({steps_, t_, t_stop, res.wall_s, steps_ / std::max(res.wall_s, 1e-9)});

  if (probe && !res.samples.empty() && !is_failure(res.reason)) probe->summary(res);
  // Weak compressibility judged where results are measured: the median
  // V_max/c of the samples in the run's second half (scene.hpp, StabilitySpec).
  std::vector<double> late;
  for (const auto& smp : res.samples)
    if (smp.t >= 0.5 * res.t) late.push_back(smp.get("mach"));
  if (late.size() >= 3) {
    std::sort(late.begin(), late.end());
    const double med = late[late.size() / 2], top = late.back();
    res.summary["mach_late_median"] = med;
    res.summary["mach_late_max"] = top;
    if (med > scene_.stability.max_mach) {
      char buf[300];
      std::snprintf(buf, sizeof buf,
                    "V_max/c over the run's second half: median %.3g, max %.3g, above %.3g "
                    "(c = %.3g m/s): weak compressibility needs c >= 10 V_max; results of this run "
                    "are not those of a nearly incompressible liquid",
                    med, top, scene_.stability.max_mach, eos_.c);
      warnings_.push_back(buf);
    }
  }
  res.warnings = warnings_;
  res.summary["max_mach"] = max_mach_;
  res.summary["max_compression"] = max_compression_;
  if (steps_ > 0) {
    res.summary["min_dt"] = dt_min_, res.summary["max_dt"] = dt_max_;
    res.summary["mean_dt"] = t_ / static_cast<double>(steps_);
    if (const long k = dt_bound_[0] + dt_bound_[1] + dt_bound_[2]; k > 0) {
      res.summary["dt_bound_sound"] = static_cast<double>(dt_bound_[0]) / k;
      res.summary["dt_bound_force"] = static_cast<double>(dt_bound_[1]) / k;
      res.summary["dt_bound_viscous"] = static_cast<double>(dt_bound_[2]) / k;
    }
  }
  if (scene_.numerics.mass_scaling != 1.0)
    res.summary["mass_scaling"] = scene_.numerics.mass_scaling;
  if (const auto& iv = scene_.forces.interfacial_viscosity) {
    res.summary["eta_star"] = iv->eta_star;
    res.summary["slip_length_set"] = iv->slip_length;  // inf (JSON null) for eta* = 0
  }
  return res;
}

template RunResult Simulation<2>::run(const ProgressFn&);

}  // namespace dca::core
