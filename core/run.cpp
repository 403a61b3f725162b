// The run loop: steps, probes at their cadence, stop rules, VTK frames, progress.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <limits>

#include "core/simulation.hpp"
#include "core/stats.hpp"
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
  res.neighbours_mean = neighbours_mean();
  const SteadySpec steady_spec = scene_.steady.value_or(with_defaults<SteadySpec>());
  SteadySignal signal(steady_spec);
  const long probe_every = scene_.droplet_probe   ? static_cast<long>(scene_.droplet_probe->every)
                           : scene_.sessile_probe ? static_cast<long>(scene_.sessile_probe->every)
                           : scene_.slip_probe    ? static_cast<long>(scene_.slip_probe->every)
                           : scene_.tube_probe    ? static_cast<long>(scene_.tube_probe->every)
                                                  : 0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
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
              {"v_rms", m.v_rms},
              {"dt", dt_},
              {"mach", mach_now_},
              {"compression", compression_now_}}};
    res.samples.push_back(std::move(s));
    // A failed fit adds nothing: the steady test needs measured angles.
    if (std::isfinite(m.theta_mean)) signal.add(t_, m.theta_mean, 0.0);
  };
  auto probe_slip = [&] {
    const SlipMeasurement m = measure_slip();
    res.samples.push_back({t_,
                           steps_,
                           {{"slip_mean", m.ok ? m.slip_mean : nan},
                            {"slip_bottom", m.ok ? m.slip_bottom : nan},
                            {"slip_top", m.ok ? m.slip_top : nan},
                            {"shear_rate", m.ok ? m.shear_rate : nan},
                            {"u_mid", m.ok ? m.u_mid : nan},
                            {"u_first_bottom", m.u_first_bottom},
                            {"u_first_top", m.u_first_top},
                            {"n", static_cast<double>(m.n)},
                            {"dt", dt_},
                            {"mach", mach_now_},
                            {"compression", compression_now_}}});
    if (m.ok) signal.add(t_, m.slip_mean, 0.0);
  };
  // Tube: the contact-line speed on each wall is the least-squares slope of its
  // height over the samples of the last speed_window; "stable" per TubeProbeSpec.
  const TubeProbeSpec tube_spec = scene_.tube_probe.value_or(with_defaults<TubeProbeSpec>());
  const double v_sub = scene_.substrate ? scene_.substrate->speed : 0.0;
  const double settle = scene_.substrate ? scene_.substrate->settle : 0.0;
  std::vector<double> th, th_t, tl, tr, cav, vtv, film;  // kept samples (th_t: their times)
  struct Contact {
    double t, yl, yr;
  };
  std::deque<Contact> contacts;
  auto slope = [&](auto get) {
    double st = 0, sy = 0, stt = 0, sty = 0;
    const double n = static_cast<double>(contacts.size());
    for (const auto& c : contacts) {
      const double tt = c.t - contacts.back().t, y = get(c);
      st += tt, sy += y, stt += tt * tt, sty += tt * y;
    }
    const double det = n * stt - st * st;
    return (n >= 3 && det > 0) ? (n * sty - st * sy) / det : nan;
  };
  auto probe_tube = [&] {
    const TubeMeasurement m = measure_tube();
    double vl = nan, vr = nan;
    if (m.ok) {
      contacts.push_back({t_, m.y_contact_left, m.y_contact_right});
      while (!contacts.empty() && contacts.front().t < t_ - tube_spec.speed_window - 1e-15)
        contacts.pop_front();
      vl = slope([](const Contact& c) { return c.yl; });
      vr = slope([](const Contact& c) { return c.yr; });
    }
    const double vt = 0.5 * (vl + vr), travelled = v_sub * std::max(0.0, t_ - settle);
    const double ca = scene_.material.eta * std::abs(vt) / tube_spec.gamma;
    bool stable = m.ok && t_ >= settle;
    if (stable && v_sub > 0)
      stable = travelled >= tube_spec.skip_travel && std::isfinite(vt) &&
               std::abs(std::abs(vl) / v_sub - 1) <= tube_spec.speed_tol &&
               std::abs(std::abs(vr) / v_sub - 1) <= tube_spec.speed_tol;
    if (stable) {
      th.push_back(m.theta_mean);
      th_t.push_back(t_);
      tl.push_back(m.theta_left);
      tr.push_back(m.theta_right);
      if (v_sub > 0) cav.push_back(ca), vtv.push_back(vt);
      // Liquid on a wall above the fitted contact line: a film (left when receding).
      film.push_back(
          std::max(m.y_first_left - m.y_contact_left, m.y_first_right - m.y_contact_right));
    }
    res.samples.push_back({t_,
                           steps_,
                           {{"theta_left", m.ok ? m.theta_left : nan},
                            {"theta_right", m.ok ? m.theta_right : nan},
                            {"theta_mean", m.ok ? m.theta_mean : nan},
                            {"y_contact_left", m.ok ? m.y_contact_left : nan},
                            {"y_contact_right", m.ok ? m.y_contact_right : nan},
                            {"y_first_left", m.y_first_left},
                            {"y_first_right", m.y_first_right},
                            {"y_apex", m.ok ? m.y_apex : nan},
                            {"radius", m.ok ? m.radius : nan},
                            {"circle_x", m.ok ? m.circle_x : nan},
                            {"circle_y", m.ok ? m.circle_y : nan},
                            {"x_wall_left", m.x_wall_left},
                            {"x_wall_right", m.x_wall_right},
                            {"rms", m.ok ? m.rms : nan},
                            {"v_t_left", vl},
                            {"v_t_right", vr},
                            {"v_t", vt},
                            {"ca", ca},
                            {"travel", travelled},
                            {"stable", stable ? 1.0 : 0.0},
                            {"dt", dt_},
                            {"mach", mach_now_},
                            {"compression", compression_now_}}});
  };
  // Tube steady stop: theta_d's standard error (autocorrelated) below
  // stop_stderr over enough stable samples, and no drift: the means of the two
  // halves agree within twice their combined standard error.
  std::size_t steady_from = 0;  // with stop_window: the summary averages from here
  auto tube_steady = [&] {
    const double tol = tube_spec.stop_stderr;
    const std::size_t n = th.size();
    if (tol <= 0 || n < static_cast<std::size_t>(tube_spec.stop_min_samples)) return false;
    // Drift test: the two halves of the stable samples, or the last two
    // windows of stop_window seconds (a slow transient, e.g. a receding
    // meniscus with eta* > 0 relaxing over tens of ms, hides inside halves
    // that span only a few ms).
    std::size_t half = n / 2, first = 0;
    if (const double w = tube_spec.stop_window; w > 0) {
      if (th_t.back() - th_t.front() < 2 * w) return false;
      first = n;
      while (first > 0 && th_t[first - 1] > th_t.back() - 2 * w) --first;
      half = first;
      while (half < n && th_t[half] <= th_t.back() - w) ++half;
      if (half - first < 4 || n - half < 4) return false;
    }
    const std::vector<double> kept(th.begin() + first, th.end());
    if (!(mean_error_autocorrelated(kept).std_error <= tol)) return false;
    steady_from = first;
    const std::vector<double> a(th.begin() + first, th.begin() + half),
        b(th.begin() + half, th.end());
    const MeanError ea = mean_error_autocorrelated(a), eb = mean_error_autocorrelated(b);
    return std::abs(ea.mean - eb.mean) <=
           2.0 * std::sqrt(ea.std_error * ea.std_error + eb.std_error * eb.std_error);
  };
  auto probe = [&] {
    if (scene_.sessile_probe) return probe_sessile();
    if (scene_.slip_probe) return probe_slip();
    if (scene_.tube_probe) return probe_tube();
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
              {"dt", dt_},
              {"mach", mach_now_},
              {"compression", compression_now_}}};
    res.samples.push_back(std::move(s));
    signal.add(t_, d.gamma, d.shape_error);
  };

  frame();
  if (probe_every) probe();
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
      probe();
      if (scene_.steady && !scene_.tube_probe && signal.steady()) {
        res.reason = Termination::steady;
        break;
      }
      if (scene_.tube_probe && tube_steady()) {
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

  if (probe_every && !res.samples.empty() && !is_failure(res.reason)) {
    // Reported values are means over the last window (the signals oscillate);
    // a droplet's shape error is the largest in that window.
    const double t1 = res.samples.back().t, t0 = t1 - steady_spec.window;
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
    if (!scene_.tube_probe) res.summary["window_samples"] = st.n;
    if (scene_.tube_probe) {
      // A steady stop with stop_window reports the last two windows only.
      const std::size_t k0 = res.reason == Termination::steady ? steady_from : 0;
      auto tail = [k0](std::vector<double>& v) {
        if (k0 > 0 && k0 < v.size()) v.erase(v.begin(), v.begin() + static_cast<long>(k0));
      };
      for (auto* v : {&th, &tl, &tr, &cav, &vtv, &film}) tail(*v);
      const MeanError e = mean_error_autocorrelated(th);
      res.summary["theta_d"] = e.mean;
      res.summary["theta_d_stderr"] = e.std_error;
      res.summary["theta_d_std"] = e.stddev;
      res.summary["theta_d_tau"] = e.tau;
      res.summary["theta_left"] = mean_error_autocorrelated(tl).mean;
      res.summary["theta_right"] = mean_error_autocorrelated(tr).mean;
      res.summary["samples"] = static_cast<double>(th.size());
      res.summary["ca"] = cav.empty() ? 0.0 : mean_error_autocorrelated(cav).mean;
      res.summary["v_t"] = vtv.empty() ? 0.0 : mean_error_autocorrelated(vtv).mean;
      res.summary["substrate_speed"] = v_sub;
      res.summary["film_height"] = film.empty() ? nan : mean_error_autocorrelated(film).mean;
    } else if (scene_.slip_probe) {
      res.summary["slip_length_measured"] = st.n ? st.mean : nan;
      res.summary["slip_length_std"] = st.std;
      for (const char* k :
           {"slip_bottom", "slip_top", "shear_rate", "u_first_bottom", "u_first_top"})
        res.summary[k] = mean_of(k);
    } else if (scene_.sessile_probe) {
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
  if (steps_ > 0) res.summary["min_dt"] = dt_min_, res.summary["max_dt"] = dt_max_;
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
