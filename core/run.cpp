// The run loop: steps, probes at their cadence, stop rules, VTK frames, progress.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "core/simulation.hpp"
#include "core/stop_rules.hpp"
#include "core/vtk_writer.hpp"

namespace dca::core {

template <int Dim>
RunResult Simulation<Dim>::run(const ProgressFn& progress) {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  auto wall = [&] { return std::chrono::duration<double>(clock::now() - start).count(); };

  RunResult res;
  res.particles = p_.size();
  res.warnings = warnings_;
  res.neighbours_mean = neighbours_mean();
  const SteadySpec steady_spec = scene_.steady.value_or(with_defaults<SteadySpec>());
  SteadySignal signal(steady_spec);
  const long probe_every = scene_.droplet_probe   ? static_cast<long>(scene_.droplet_probe->every)
                           : scene_.sessile_probe ? static_cast<long>(scene_.sessile_probe->every)
                                                  : 0;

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
  auto probe_sessile = [&] {
    const SessileMeasurement m = measure_sessile();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    Sample s{t_,
             steps_,
             {{"theta_left", m.left.ok ? m.left.theta_deg : nan},
              {"theta_right", m.right.ok ? m.right.theta_deg : nan},
              {"theta_mean", m.theta_mean},
              {"rms_left", m.left.ok ? m.left.rms : nan},
              {"rms_right", m.right.ok ? m.right.rms : nan},
              {"x_contact_left", m.left.ok ? m.left.x_contact : nan},
              {"x_contact_right", m.right.ok ? m.right.x_contact : nan},
              {"foot_left", m.left.foot},
              {"foot_right", m.right.foot},
              {"n_left", static_cast<double>(m.left.n)},
              {"n_right", static_cast<double>(m.right.n)},
              {"y_wall", m.y_wall},
              {"kinetic_energy", m.kinetic_energy},
              {"v_rms", m.v_rms},
              {"dt", dt_}}};
    res.samples.push_back(std::move(s));
    // A failed fit adds nothing: the steady test needs measured angles.
    if (std::isfinite(m.theta_mean)) signal.add(t_, m.theta_mean, 0.0);
  };
  auto probe = [&] {
    if (scene_.sessile_probe) return probe_sessile();
    const DropletMeasurement d = measure_droplet();
    Sample s{t_,
             steps_,
             {{"gamma", d.gamma},
              {"radius", d.radius},
              {"pressure_bulk", d.pressure_bulk},
              {"pressure_eos_bulk", d.pressure_eos_bulk},
              {"pressure_virial_bulk", d.pressure_virial_bulk},
              {"rho_bulk", d.rho_bulk},
              {"shape_error", d.shape_error},
              {"kinetic_energy", d.kinetic_energy},
              {"v_rms", d.v_rms},
              {"dt", dt_}}};
    res.samples.push_back(std::move(s));
    signal.add(t_, d.gamma, d.shape_error);
  };

  frame();
  if (probe_every) probe();
  double last_report = 0;
  res.reason = Termination::time_limit;
  while (true) {
    if (t_ >= scene_.time.t_max) {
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
      probe();
      if (scene_.steady && signal.steady()) {
        res.reason = Termination::steady;
        break;
      }
    }
    if (progress && (steps_ % 16 == 0)) {
      const double w = wall();
      if (w - last_report >= 0.5) {
        last_report = w;
        progress({steps_, t_, scene_.time.t_max, w, steps_ / std::max(w, 1e-9)});
      }
    }
  }
  res.steps = steps_;
  res.t = t_;
  res.wall_s = wall();
  if (progress)
    progress({steps_, t_, scene_.time.t_max, res.wall_s, steps_ / std::max(res.wall_s, 1e-9)});

  if (probe_every && !res.samples.empty() && !is_failure(res.reason)) {
    // Reported values are means over the last window (the signals oscillate);
    // a droplet's shape error is the largest in that window.
    const double t1 = res.samples.back().t, t0 = t1 - steady_spec.window;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    auto mean_of = [&](const char* key) {
      double s = 0;
      int n = 0;
      for (const auto& smp : res.samples) {
        const double v = smp.get(key);
        if (smp.t > t0 && std::isfinite(v)) s += v, ++n;
      }
      return n ? s / n : nan;
    };
    const auto st = signal.stats(t0, t1);
    res.summary["window_samples"] = st.n;
    if (scene_.sessile_probe) {
      for (const char* k : {"theta_left", "theta_right", "rms_left", "rms_right", "x_contact_left",
                            "x_contact_right", "foot_left", "foot_right"})
        res.summary[k] = mean_of(k);
      res.summary["theta_s"] = st.n ? st.mean : nan;
      res.summary["theta_std"] = st.std;
    } else {
      res.summary["gamma"] = st.mean;
      res.summary["gamma_std"] = st.std;
      res.summary["shape_error"] = st.shape_max;
      for (const char* k : {"radius", "pressure_bulk", "rho_bulk"}) res.summary[k] = mean_of(k);
    }
  }
  return res;
}

template RunResult Simulation<2>::run(const ProgressFn&);

}  // namespace dca::core
