#include "studies/study_runner.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <iterator>
#include <map>
#include <mutex>
#include <thread>

#include "core/errors.hpp"
#include "core/version.hpp"
#include "studies/calibration_json.hpp"

using nlohmann::json;

namespace dca::studies {
namespace {

using Clock = std::chrono::steady_clock;

void finish_calibration(const Plan& plan, db::Store& store, StudyReport& rep) {
  const auto& spec = plan.spec;
  std::vector<std::int64_t> ids;
  try {
    if (spec.type == StudyType::surface_tension) {
      std::vector<SurfaceTensionPoint> pts;
      for (std::size_t k = 0; k < plan.runs.size(); ++k) {
        if (rep.outcomes[k].run_id == 0) continue;
        ids.push_back(rep.outcomes[k].run_id);
        pts.push_back(surface_tension_point(plan.runs[k].scene.forces.pair_force->strengths.alpha1,
                                            rep.outcomes[k].result));
      }
      auto res = fit_surface_tension(plan.runs.front().scene.name, std::move(pts), spec.target);
      res.wall_s = rep.wall_s;
      rep.calibration = to_json(res);
    } else {
      std::vector<ContactAnglePoint> pts;
      for (std::size_t k = 0; k < plan.runs.size(); ++k) {
        if (rep.outcomes[k].run_id == 0) continue;
        ids.push_back(rep.outcomes[k].run_id);
        pts.push_back(contact_angle_point(plan.runs[k].scene.forces.pair_force->strengths.alpha2,
                                          rep.outcomes[k].result));
      }
      const auto& s0 = plan.runs.front().scene;
      auto res = fit_contact_angle(s0.name, s0.forces.pair_force->strengths.alpha1, std::move(pts),
                                   spec.target);
      res.wall_s = rep.wall_s;
      rep.calibration = to_json(res);
    }
  } catch (const std::exception& e) {
    rep.calibration_error = e.what();
    return;
  }
  rep.calibration["study"] = spec.name;
  rep.calibration["model"] = model_of(plan.runs.front().scene);
  db::ResultRecord r;
  r.study_id = rep.study_id;
  r.kind = to_string(spec.type);
  r.result_json = rep.calibration.dump();
  r.run_ids = ids;
  rep.calibration_id = store.store_calibration(r);
}

}  // namespace

std::size_t particle_count(const core::Scene& s) {
  std::size_t n = 0;
  for (const auto& b : s.blocks)
    n += static_cast<std::size_t>(b.cells[0]) * b.cells[1] * (s.dimension == 3 ? b.cells[2] : 1);
  return n;
}

int default_cores() {
  return omp_get_num_procs();
}

const char* to_string(RunStatus s) {
  switch (s) {
    case RunStatus::reused:
      return "reused";
    case RunStatus::ran:
      return "ran";
    case RunStatus::failed:
      return "failed";
  }
  return "ran";
}

Parallelism choose_parallelism(std::size_t runs, int cores, int jobs, int threads,
                               std::size_t particles) {
  Parallelism p;
  cores = std::max(cores, 1);
  const int n = static_cast<int>(std::min<std::size_t>(runs, 1 << 20));
  if (jobs > 0) {
    p.jobs = std::max(1, std::min(jobs, std::max(n, 1)));
    p.threads = threads > 0 ? threads : std::max(1, cores / p.jobs);
    p.how = "--jobs " + std::to_string(jobs) + ": " + std::to_string(p.jobs) +
            " run(s) at a time, " + std::to_string(p.threads) + " thread(s) each";
    return p;
  }
  if (threads > 0) {
    p.threads = threads;
    p.jobs = std::max(1, std::min(std::max(n, 1), cores / threads));
    p.how = std::to_string(p.jobs) + " run(s) at a time with --threads " + std::to_string(threads);
    return p;
  }
  if (n == 0) {
    p.how = "nothing to run: every planned run is stored";
  } else if (n >= 2 && particles < kParallelRunsBelow) {
    p.jobs = std::min(n, cores);
    p.threads = std::max(1, cores / p.jobs);
    p.how = std::to_string(p.jobs) + " runs at a time, " + std::to_string(p.threads) +
            " thread(s) each: runs of " + std::to_string(particles) + " particles (< " +
            std::to_string(kParallelRunsBelow) + ") give threads little work per step";
  } else {
    p.jobs = 1;
    p.threads = cores;
    p.how = "one run at a time with " + std::to_string(cores) + " threads" +
            (n >= 2 ? " (runs of " + std::to_string(particles) +
                          " particles: the same throughput as parallel runs, measured, and no "
                          "core idles behind the last long run)"
                    : std::string(" (one run to do)"));
  }
  return p;
}

std::vector<bool> stored_runs(const Plan& plan, db::Store& store) {
  std::vector<bool> out;
  for (const auto& r : plan.runs) out.push_back(store.find_run(r.hash).has_value());
  return out;
}

double estimate_eta(const std::vector<RunningRun>& running, std::size_t queued, double mean_run_s,
                    int jobs) {
  double work = 0, longest = 0;
  for (const auto& r : running) {
    const double f = std::min(r.fraction, 1.0);
    double rest = -1;
    if (f >= 0.05 && r.elapsed_s > 0)
      rest = r.elapsed_s * (1 - f) / f;
    else if (mean_run_s >= 0)
      rest = std::max(mean_run_s - r.elapsed_s, 0.0);
    if (rest < 0) return -1;
    work += rest;
    longest = std::max(longest, rest);
  }
  if (queued > 0) {
    if (mean_run_s < 0) return -1;
    work += static_cast<double>(queued) * mean_run_s;
  }
  return std::max(work / std::max(jobs, 1), longest);
}

StudyReport run_study(const Plan& plan, db::Store& store, const RunOptions& opt) {
  const auto t0 = Clock::now();
  StudyReport rep;
  rep.name = plan.spec.name;
  rep.planned = plan.runs.size();
  rep.outcomes.resize(plan.runs.size());
  rep.study_id = store.ensure_study(plan.spec.name, to_string(plan.spec.type),
                                    plan.spec.source.dump(), plan.spec_hash);

  std::vector<std::size_t> todo;
  for (std::size_t k = 0; k < plan.runs.size(); ++k) {
    if (auto rec = store.find_run(plan.runs[k].hash)) {
      auto& o = rep.outcomes[k];
      o.status = RunStatus::reused;
      o.run_id = rec->id;
      o.result = result_from_record(*rec);
      store.link_run(rep.study_id, rec->id, plan.runs[k].point.dump());
      ++rep.reused;
      if (rec->git_hash != core::git_hash()) ++rep.reused_other_build;
    } else {
      todo.push_back(k);
    }
  }
  const int cores = opt.cores > 0 ? opt.cores : default_cores();
  std::size_t particles = 0;
  for (auto k : todo) particles = std::max(particles, particle_count(plan.runs[k].scene));
  rep.parallel = choose_parallelism(todo.size(), cores, opt.jobs, opt.threads, particles);

  std::mutex mu;  // guards the store, the report and the progress state
  StudyProgress prog;
  prog.total = rep.planned;
  prog.done = prog.reused = rep.reused;
  std::map<std::size_t, double> running;
  std::map<std::size_t, Clock::time_point> started;  // when each running run was first seen
  double ran_wall = 0;
  std::size_t ran_count = 0;
  auto last_report = Clock::now() - std::chrono::hours(1);
  // Called with mu held.
  auto report = [&](bool force) {
    if (!opt.progress) return;
    const auto now = Clock::now();
    if (!force &&
        std::chrono::duration<double>(now - last_report).count() < opt.progress_interval_s)
      return;
    last_report = now;
    prog.running.clear();
    for (const auto& [k, f] : running) prog.running.push_back({k, f});
    prog.wall_s = std::chrono::duration<double>(now - t0).count();
    const std::size_t left = prog.total - prog.done;
    for (auto it = started.begin(); it != started.end();)
      it = running.count(it->first) ? std::next(it) : started.erase(it);
    std::vector<RunningRun> now_running;
    for (const auto& [k, f] : running) {
      const auto st = started.try_emplace(k, now).first->second;
      now_running.push_back({f, std::chrono::duration<double>(now - st).count()});
    }
    const std::size_t queued = left > running.size() ? left - running.size() : 0;
    prog.eta_s = estimate_eta(now_running, queued,
                              ran_count > 0 ? ran_wall / static_cast<double>(ran_count) : -1,
                              rep.parallel.jobs);
    opt.progress(prog);
  };
  {
    std::lock_guard<std::mutex> lk(mu);
    report(true);
  }

  // Two locks: `mu` for the report and progress, `store_mu` for the store, so
  // a store write waiting on another process's lock does not stall the others.
  std::mutex store_mu;
  // Stores a run that ended (here or on a worker rank) and counts it.
  auto finish = [&](std::size_t k, ExecutedRun&& e) {
    const PlannedRun& pr = plan.runs[k];
    RunOutcome o = std::move(e.outcome);
    if (e.record) {
      std::lock_guard<std::mutex> lk(store_mu);
      o.run_id = store.store_run(*e.record, e.samples, rep.study_id, pr.point.dump(),
                                 e.snapshot ? &*e.snapshot : nullptr);
    }
    std::lock_guard<std::mutex> lk(mu);
    running.erase(k);
    ++prog.done;
    if (o.status == RunStatus::ran) ++prog.ran, ++rep.ran;
    if (o.status == RunStatus::failed) ++prog.failed, ++rep.failed;
    ran_wall += o.result.wall_s;
    ++ran_count;
    rep.outcomes[k] = std::move(o);
    report(true);
  };
  if (opt.remote) {
    rep.parallel.jobs = opt.remote->workers();
    rep.parallel.threads = opt.threads > 0 ? opt.threads : opt.remote->default_threads();
    rep.parallel.how = todo.empty() ? "nothing to run: every planned run is stored"
                                    : std::to_string(rep.parallel.jobs) + " MPI worker rank(s), " +
                                          std::to_string(rep.parallel.threads) +
                                          " thread(s) per run, runs handed out as workers free up";
    opt.remote->run_all(
        plan, todo, rep.parallel.threads,
        [&](std::size_t k, ExecutedRun&& e) { finish(k, std::move(e)); },
        [&](const std::vector<WorkerState>& w) {
          std::lock_guard<std::mutex> lk(mu);
          prog.workers = rep.workers = w;
          running.clear();
          for (const auto& x : w)
            if (x.run >= 0) running[static_cast<std::size_t>(x.run)] = x.fraction;
          report(false);
        });
  } else {
    std::atomic<std::size_t> next{0};
    std::atomic<bool> stop{false};
    std::exception_ptr fatal;  // the first error that is not a run's own (guarded by mu)
    auto worker = [&] {
      for (;;) {
        const std::size_t slot = next.fetch_add(1);
        if (slot >= todo.size() || stop) return;
        const std::size_t k = todo[slot];
        try {
          const double t_end = std::max(expected_sim_time(plan.runs[k].scene), 1e-300);
          {
            std::lock_guard<std::mutex> lk(mu);
            running[k] = 0;
            started[k] = Clock::now();
            report(false);
          }
          ExecutedRun e = execute_run(plan.runs[k], rep.parallel.threads, [&](double t) {
            std::lock_guard<std::mutex> lk(mu);
            running[k] = t / t_end;
            report(false);
          });
          finish(k, std::move(e));
        } catch (...) {
          // The store failed: stop the study, whatever the run did.
          std::lock_guard<std::mutex> lk(mu);
          if (!fatal) fatal = std::current_exception();
          stop = true;
          return;
        }
      }
    };
    std::vector<std::thread> pool;
    try {
      for (int j = 1; j < rep.parallel.jobs; ++j) pool.emplace_back(worker);
    } catch (...) {
      // No more threads could start: those started and this one do the work.
    }
    worker();
    for (auto& t : pool) t.join();
    if (fatal) std::rethrow_exception(fatal);
  }

  rep.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  if (plan.spec.type != StudyType::sweep && !plan.runs.empty())
    finish_calibration(plan, store, rep);
  return rep;
}

}  // namespace dca::studies
