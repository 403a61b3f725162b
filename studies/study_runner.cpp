#include "studies/study_runner.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <iterator>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include "core/version.hpp"
#include "studies/calibration_study.hpp"

namespace dca::studies {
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
    case RunStatus::abandoned:
      return "abandoned";
    case RunStatus::not_run:
      return "not_run";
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

namespace {

using Clock = std::chrono::steady_clock;
// Takes a run that ended (here or on a worker rank): stores and counts it.
using FinishFn = std::function<void(std::size_t, ExecutedRun&&)>;

// The runs the store already holds are reused (and linked to this study);
// returns the plan indices left to run.
std::vector<std::size_t> reuse_stored(const Plan& plan, db::Store& store, StudyReport& rep) {
  std::vector<std::size_t> todo;
  for (std::size_t k = 0; k < plan.runs.size(); ++k) {
    if (auto rec = store.find_run(plan.runs[k].hash)) {
      auto& o = rep.outcomes[k];
      o.status = RunStatus::reused;
      o.run_id = rec->id;
      o.result = result_from_record(*rec);
      o.recorded = true;
      store.link_run(rep.study_id, rec->id, plan.runs[k].point.dump());
      ++rep.reused;
      if (rec->git_hash != core::git_hash()) ++rep.reused_other_build;
    } else {
      todo.push_back(k);
    }
  }
  return todo;
}

// A study's progress state and the callback it feeds: which runs are running
// and how far, how long the finished ones took (for the ETA). The caller
// holds one mutex around every call.
class ProgressTracker {
 public:
  ProgressTracker(const RunOptions& opt, const StudyReport& rep, Clock::time_point t0)
      : opt_(opt), rep_(rep), t0_(t0) {
    prog_.total = rep.planned;
    prog_.done = prog_.reused = rep.reused;
  }
  void started(std::size_t k) {
    running_[k] = 0;
    started_[k] = Clock::now();
  }
  void advanced(std::size_t k, double fraction) { running_[k] = fraction; }
  void finished(std::size_t k, const RunOutcome& o) {
    running_.erase(k);
    ++prog_.done;
    if (o.status == RunStatus::ran) ++prog_.ran;
    if (o.status == RunStatus::failed) ++prog_.failed;
    ran_wall_ += o.result.wall_s;
    ++ran_count_;
  }
  // A distributed study: the workers' runs replace the running set.
  void workers(const std::vector<WorkerState>& w) {
    prog_.workers = w;
    running_.clear();
    for (const auto& x : w)
      if (x.run >= 0) running_[static_cast<std::size_t>(x.run)] = x.fraction;
  }
  // At most once per progress interval unless forced.
  void report(bool force) {
    if (!opt_.progress) return;
    const auto now = Clock::now();
    if (!force &&
        std::chrono::duration<double>(now - last_report_).count() < opt_.progress_interval_s)
      return;
    last_report_ = now;
    prog_.running.clear();
    for (const auto& [k, f] : running_) prog_.running.push_back({k, f});
    prog_.wall_s = std::chrono::duration<double>(now - t0_).count();
    const std::size_t left = prog_.total - prog_.done;
    for (auto it = started_.begin(); it != started_.end();)
      it = running_.count(it->first) ? std::next(it) : started_.erase(it);
    // A run on a worker rank is timed from when its state first showed it.
    std::vector<RunningRun> now_running;
    for (const auto& [k, f] : running_) {
      const auto st = started_.try_emplace(k, now).first->second;
      now_running.push_back({f, std::chrono::duration<double>(now - st).count()});
    }
    const std::size_t queued = left > running_.size() ? left - running_.size() : 0;
    prog_.eta_s = estimate_eta(now_running, queued,
                               ran_count_ > 0 ? ran_wall_ / static_cast<double>(ran_count_) : -1,
                               rep_.parallel.jobs);
    opt_.progress(prog_);
  }

 private:
  const RunOptions& opt_;
  const StudyReport& rep_;
  Clock::time_point t0_;
  StudyProgress prog_;
  std::map<std::size_t, double> running_;
  std::map<std::size_t, Clock::time_point> started_;  // when each running run was first seen
  double ran_wall_ = 0;
  std::size_t ran_count_ = 0;
  Clock::time_point last_report_ = Clock::now() - std::chrono::hours(1);
};

double seconds(Clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

// Whether a run in flight goes on after a stop request: only if its own rate
// says it ends within the grace time counted from when this process first
// saw the request (a run without a rate yet, under 5 % done, does not).
class StopGrace {
 public:
  explicit StopGrace(const StopRequest* stop) : stop_(stop) {}
  bool requested() const { return stop_ && stop_->requested(); }
  bool keep_going(Clock::time_point started, double fraction) {
    if (!requested()) return true;
    const auto now = Clock::now();
    Clock::time_point seen;
    {
      std::lock_guard<std::mutex> lk(mu_);
      if (!seen_) seen_ = now;
      seen = *seen_;
    }
    const double since = seconds(now - seen), grace = stop_->grace_s;
    if (since >= grace || fraction < 0.05) return false;
    const double rest = seconds(now - started) * (1 - fraction) / fraction;
    return since + rest <= grace;
  }

 private:
  const StopRequest* stop_;
  std::mutex mu_;
  std::optional<Clock::time_point> seen_;
};

// The runs `todo` in this process, rep.parallel.jobs at a time.
void run_here(const Plan& plan, const std::vector<std::size_t>& todo, const StudyReport& rep,
              std::mutex& mu, ProgressTracker& progress, const FinishFn& finish, StopGrace& grace) {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::exception_ptr fatal;  // the first error that is not a run's own (guarded by mu)
  auto worker = [&] {
    for (;;) {
      if (stop || grace.requested()) return;
      const std::size_t slot = next.fetch_add(1);
      if (slot >= todo.size()) return;
      const std::size_t k = todo[slot];
      try {
        const double t_end = std::max(expected_sim_time(plan.runs[k].scene), 1e-300);
        {
          std::lock_guard<std::mutex> lk(mu);
          progress.started(k);
          progress.report(false);
        }
        const auto started = Clock::now();
        double fraction = 0;
        ExecutedRun e = execute_run(
            plan.runs[k], rep.parallel.threads,
            [&](double t) {
              fraction = t / t_end;
              std::lock_guard<std::mutex> lk(mu);
              progress.advanced(k, fraction);
              progress.report(false);
            },
            [&] { return grace.keep_going(started, fraction); });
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

// The runs `todo` on the MPI worker ranks, handed out as they free up.
void run_remote(const Plan& plan, const std::vector<std::size_t>& todo, const RunOptions& opt,
                StudyReport& rep, std::mutex& mu, ProgressTracker& progress,
                const FinishFn& finish) {
  rep.parallel.jobs = opt.remote->workers();
  rep.parallel.threads = opt.threads > 0 ? opt.threads : opt.remote->default_threads();
  rep.parallel.how = todo.empty() ? "nothing to run: every planned run is stored"
                                  : std::to_string(rep.parallel.jobs) + " MPI worker rank(s), " +
                                        std::to_string(rep.parallel.threads) +
                                        " thread(s) per run, runs handed out as workers free up";
  opt.remote->run_all(
      plan, todo, rep.parallel.threads, finish,
      [&](const std::vector<WorkerState>& w) {
        std::lock_guard<std::mutex> lk(mu);
        rep.workers = w;
        progress.workers(w);
        progress.report(false);
      },
      opt.stop);
}

// Both run_plan and run_plan_unstored: `store` null keeps nothing.
StudyReport run_plan_in(const Plan& plan, db::Store* store, const RunOptions& opt) {
  const auto t0 = Clock::now();
  StudyReport rep;
  rep.name = plan.spec.name;
  rep.planned = plan.runs.size();
  rep.outcomes.resize(plan.runs.size());
  std::vector<std::size_t> todo;
  if (store) {
    rep.study_id = store->ensure_study(plan.spec.name, to_string(plan.spec.type),
                                       plan.spec.source.dump(), plan.spec_hash);
    todo = reuse_stored(plan, *store, rep);
  } else {
    for (std::size_t k = 0; k < plan.runs.size(); ++k) todo.push_back(k);
  }
  const int cores = opt.cores > 0 ? opt.cores : default_cores();
  std::size_t particles = 0;
  for (auto k : todo) particles = std::max(particles, particle_count(plan.runs[k].scene));
  rep.parallel = choose_parallelism(todo.size(), cores, opt.jobs, opt.threads, particles);

  std::mutex mu;  // guards the report and the progress state
  ProgressTracker progress(opt, rep, t0);
  {
    std::lock_guard<std::mutex> lk(mu);
    progress.report(true);
  }
  // A second lock for the store, so that a store write waiting on another
  // process's lock does not stall the others' progress.
  std::mutex store_mu;
  std::vector<char> finished(plan.runs.size(), 0);  // guarded by mu
  const FinishFn finish = [&](std::size_t k, ExecutedRun&& e) {
    RunOutcome o = std::move(e.outcome);
    o.recorded = e.record.has_value();
    if (e.record && store) {
      std::lock_guard<std::mutex> lk(store_mu);
      o.run_id = store->store_run(*e.record, e.samples, rep.study_id, plan.runs[k].point.dump(),
                                  e.snapshot ? &*e.snapshot : nullptr);
    }
    std::lock_guard<std::mutex> lk(mu);
    progress.finished(k, o);
    if (o.status == RunStatus::ran) ++rep.ran;
    if (o.status == RunStatus::failed) ++rep.failed;
    if (o.status == RunStatus::abandoned) ++rep.abandoned;
    finished[k] = 1;
    rep.outcomes[k] = std::move(o);
    progress.report(true);
  };
  StopGrace grace(opt.stop);
  if (opt.remote)
    run_remote(plan, todo, opt, rep, mu, progress, finish);
  else
    run_here(plan, todo, rep, mu, progress, finish, grace);

  rep.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  if (grace.requested()) rep.interrupted = opt.stop->signal();
  if (opt.remote && rep.interrupted)
    for (std::size_t k : opt.remote->in_flight_runs()) {
      rep.outcomes[k].status = RunStatus::abandoned;
      rep.outcomes[k].error = "abandoned on its worker rank: the study was asked to stop";
      ++rep.abandoned;
      finished[k] = 1;
    }
  for (std::size_t k : todo)
    if (!finished[k]) {
      rep.outcomes[k].status = RunStatus::not_run;
      ++rep.not_run;
    }
  // A calibration needs all its runs: an interrupted one is fitted on resume.
  if (plan.spec.type != StudyType::sweep && !plan.runs.empty() && !rep.interrupted)
    finish_calibration(plan, store, rep);
  return rep;
}

}  // namespace

StudyReport run_plan(const Plan& plan, db::Store& store, const RunOptions& opt) {
  return run_plan_in(plan, &store, opt);
}

StudyReport run_plan_unstored(const Plan& plan, const RunOptions& opt) {
  return run_plan_in(plan, nullptr, opt);
}

}  // namespace dca::studies
