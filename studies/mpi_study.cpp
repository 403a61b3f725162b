#include "studies/mpi_study.hpp"

#include <cstdio>
#include <cstdlib>
#include <string>

#ifdef DCA_HAVE_MPI
// The C API only: the deprecated C++ bindings would need libmpi_cxx.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#include <omp.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <deque>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <thread>
#include <vector>

#include "core/errors.hpp"
#include "core/scene_io/scene_json.hpp"
#include "studies/run_message.hpp"
#endif

namespace dca::studies::mpi {

int launched_size() {
  // Open MPI's mpirun, MPICH's Hydra and srun --mpi=pmi2 say the size. Under
  // srun --mpi=pmix only the rank is in the environment; the step's task
  // count is then SLURM's (a batch script's own environment has no PMIX_RANK,
  // so a plain dca inside a job is not taken for a distributed one).
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}) {
    if (const char* s = std::getenv(v)) {
      const int n = std::atoi(s);
      if (n > 0) return n;
    }
  }
  if (std::getenv("PMIX_RANK"))
    if (const char* s = std::getenv("SLURM_STEP_NUM_TASKS")) {
      const int n = std::atoi(s);
      if (n > 0) return n;
    }
  return 1;
}

#ifndef DCA_HAVE_MPI

bool built_with_mpi() {
  return false;
}
Session::Session() {}
Session::~Session() {}
bool Session::lost_workers() {
  return false;
}
void Session::abort_job(int code) {
  std::_Exit(code);
}
std::unique_ptr<RemoteExecutor> make_dispatcher(const Session&, int, const DispatchOptions&) {
  return nullptr;
}
int serve_runs(const Session&) {
  return 1;
}

#else

using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

enum Tag : int { kRun = 1, kStop = 2, kResult = 3, kProgress = 4, kHello = 5 };

// Cores for each worker on this node: the node's processors shared by the
// worker ranks placed there (rank 0 only dispatches and is not counted).
int g_threads_here = 1;
bool g_lost = false;  // a worker rank was lost in this process's session

void send(const json& j, int dest, int tag) {
  const std::vector<std::uint8_t> b = json::to_cbor(j);
  MPI_Send(b.data(), static_cast<int>(b.size()), MPI_BYTE, dest, tag, MPI_COMM_WORLD);
}

// A message from `source` (or any), if one is waiting.
bool poll(int source, int& from, int& tag, json& body) {
  int flag = 0;
  MPI_Status st;
  MPI_Iprobe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
  if (!flag) return false;
  int n = 0;
  MPI_Get_count(&st, MPI_BYTE, &n);
  std::vector<std::uint8_t> b(static_cast<std::size_t>(n));
  MPI_Recv(b.data(), n, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  from = st.MPI_SOURCE;
  tag = st.MPI_TAG;
  body = n > 0 ? json::from_cbor(b) : json();
  return true;
}

// Polling with a short sleep instead of a blocking receive, which in Open MPI
// spins a core: on a node whose cores run the workers, rank 0 must stay idle.
void nap() {
  std::this_thread::sleep_for(std::chrono::milliseconds(2));
}

std::string hostname() {
  char h[256] = {0};
  if (gethostname(h, sizeof h - 1) != 0) return "?";
  return h;
}

class Dispatcher : public RemoteExecutor {
 public:
  Dispatcher(const Session& s, int threads, const DispatchOptions& opt)
      : size_(s.size()), threads_(threads), opt_(opt), state_(static_cast<std::size_t>(s.size())) {
    for (int r = 1; r < size_; ++r) state_[static_cast<std::size_t>(r)].rank = r;
    last_heard_.assign(static_cast<std::size_t>(size_), Clock::now());
  }
  ~Dispatcher() override {
    // Also when rank 0 leaves with an error: no worker waits forever.
    for (int r = 1; r < size_; ++r)
      if (!state_[static_cast<std::size_t>(r)].lost) send(json(), r, kStop);
  }
  int workers() const override { return size_ - 1; }
  std::size_t in_flight() const override { return in_flight_.size(); }
  std::vector<std::size_t> in_flight_runs() const override {
    std::vector<std::size_t> out;
    for (const auto& [rank, k] : in_flight_) out.push_back(k);
    return out;
  }
  int default_threads() const override { return threads_ > 0 ? threads_ : g_threads_here; }

  void run_all(const Plan& plan, const std::vector<std::size_t>& todo, int threads,
               const std::function<void(std::size_t, ExecutedRun&&)>& done,
               const std::function<void(const std::vector<WorkerState>&)>& report,
               const StopRequest* stop) override {
    std::deque<std::size_t> queue(todo.begin(), todo.end());
    std::map<int, std::size_t>& in_flight = in_flight_;  // rank -> plan index
    in_flight.clear();
    std::vector<bool> finished(plan.runs.size(), false);
    auto last_report = Clock::now() - std::chrono::hours(1);
    auto workers_view = [&] { return std::vector<WorkerState>(state_.begin() + 1, state_.end()); };
    std::optional<Clock::time_point> stop_seen;
    while (!queue.empty() || !in_flight.empty()) {
      if (stop && stop->requested()) {
        if (!stop_seen) stop_seen = Clock::now();
        queue.clear();
        if (std::chrono::duration<double>(Clock::now() - *stop_seen).count() >= stop->grace_s)
          break;  // the runs still out are abandoned; the caller ends the job
      }
      for (int r = 1; r < size_ && !queue.empty(); ++r) {
        WorkerState& w = state_[static_cast<std::size_t>(r)];
        if (w.lost || in_flight.count(r)) continue;
        const std::size_t k = queue.front();
        queue.pop_front();
        if (finished[k]) continue;
        const PlannedRun& pr = plan.runs[k];
        // A worker's own core count decides when no thread count was given.
        send({{"index", k},
              {"hash", pr.hash},
              {"point", pr.point},
              {"scene", core::scene_to_json(pr.scene)},
              {"threads", threads_ > 0 ? threads : 0}},
             r, kRun);
        in_flight[r] = k;
        w.run = static_cast<long>(k);
        w.fraction = 0;
        last_heard_[static_cast<std::size_t>(r)] = Clock::now();
      }
      if (in_flight.empty() && !queue.empty())
        throw std::runtime_error("every worker rank is lost; " + std::to_string(queue.size()) +
                                 " run(s) not done (the stored ones stay: rerun the same command)");
      int from = 0, tag = 0;
      json m;
      if (poll(MPI_ANY_SOURCE, from, tag, m)) {
        WorkerState& w = state_[static_cast<std::size_t>(from)];
        last_heard_[static_cast<std::size_t>(from)] = Clock::now();
        if (tag == kHello) {
          w.host = m.value("host", "");
        } else if (tag == kProgress) {
          const std::size_t k = m.at("index");
          if (k < plan.runs.size())
            w.fraction =
                m.at("t").get<double>() / std::max(expected_sim_time(plan.runs[k].scene), 1e-300);
        } else if (tag == kResult) {
          const std::size_t k = m.at("index");
          if (w.lost) w.lost = false;  // it was slow, not dead
          auto it = in_flight.find(from);
          if (it != in_flight.end() && it->second == k) in_flight.erase(it);
          w.run = -1;
          w.fraction = 0;
          ++w.runs_done;
          if (report) report(workers_view());  // before `done` reports the count
          if (k < finished.size() && !finished[k]) {
            finished[k] = true;
            done(k, run_from_message(m));
          }
        }
        continue;  // drain what is waiting before sleeping
      }
      const auto now = Clock::now();
      for (auto it = in_flight.begin(); it != in_flight.end();) {
        const auto silent =
            std::chrono::duration<double>(now - last_heard_[static_cast<std::size_t>(it->first)])
                .count();
        if (silent > opt_.heartbeat_timeout_s) {
          WorkerState& w = state_[static_cast<std::size_t>(it->first)];
          w.lost = true;
          g_lost = true;
          w.run = -1;
          queue.push_front(it->second);
          it = in_flight.erase(it);
        } else {
          ++it;
        }
      }
      if (report && std::chrono::duration<double>(now - last_report).count() >= 1.0) {
        last_report = now;
        report(workers_view());
      }
      nap();
    }
    if (report) report(workers_view());
  }

 private:
  int size_, threads_;
  DispatchOptions opt_;
  std::vector<WorkerState> state_;  // by rank; [0] unused
  std::vector<Clock::time_point> last_heard_;
  std::map<int, std::size_t> in_flight_;  // rank -> plan index, while run_all runs
};

}  // namespace

bool built_with_mpi() {
  return true;
}

Session::Session() {
  if (launched_size() <= 1) return;
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  initialised_ = true;
  // Errors come back as codes: a lost worker must not abort rank 0.
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  MPI_Comm node;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
  int is_worker = rank_ != 0, workers_here = 0;
  MPI_Allreduce(&is_worker, &workers_here, 1, MPI_INT, MPI_SUM, node);
  MPI_Comm_free(&node);
  g_threads_here = std::max(1, omp_get_num_procs() / std::max(1, workers_here));
}

Session::~Session() {
  if (initialised_ && !g_lost) MPI_Finalize();
}

bool Session::lost_workers() {
  return g_lost;
}

void Session::abort_job(int code) {
  std::fflush(stdout);
  std::fflush(stderr);
  MPI_Abort(MPI_COMM_WORLD, code);
  std::_Exit(code);  // MPI_Abort does not return; should it, leave all the same
}

std::unique_ptr<RemoteExecutor> make_dispatcher(const Session& s, int threads_per_run,
                                                const DispatchOptions& opt) {
  return std::make_unique<Dispatcher>(s, threads_per_run, opt);
}

int serve_runs(const Session& s) {
  send({{"host", hostname()}}, 0, kHello);
  // Fault injection for the tests: DCA_FAULT_KILL_WORKER=R:N makes rank R
  // kill itself (SIGKILL) when its N-th run arrives, before it sends anything
  // of that run back.
  int kill_at = 0;
  if (const char* f = std::getenv("DCA_FAULT_KILL_WORKER")) {
    int r = 0, n = 0;
    if (std::sscanf(f, "%d:%d", &r, &n) == 2 && r == s.rank()) kill_at = n;
  }
  int runs = 0;
  for (;;) {
    int from = 0, tag = 0;
    json m;
    if (!poll(0, from, tag, m)) {
      nap();
      continue;
    }
    if (tag == kStop) return 0;
    if (tag != kRun) continue;
    ++runs;
    if (kill_at > 0 && runs == kill_at) std::raise(SIGKILL);
    const std::size_t k = m.at("index");
    int threads = m.at("threads");
    if (threads <= 0) threads = g_threads_here;
    ExecutedRun e;
    try {
      PlannedRun pr;
      pr.index = k;
      pr.hash = m.at("hash");
      pr.point = m.at("point");
      pr.scene = core::parse_scene(m.at("scene"));
      auto last = Clock::now();
      e = execute_run(pr, threads, [&](double t) {
        const auto now = Clock::now();
        if (std::chrono::duration<double>(now - last).count() < 1.0) return;
        last = now;
        send({{"index", k}, {"t", t}}, 0, kProgress);
      });
    } catch (const std::exception& ex) {
      // The scene came from rank 0 already checked; should it fail here all the
      // same, the run is reported failed and not stored.
      e = ExecutedRun{};
      e.outcome.status = RunStatus::failed;
      e.outcome.error = std::string("worker rank ") + std::to_string(s.rank()) + ": " + ex.what();
    }
    send(run_to_message(k, e), 0, kResult);
  }
}

#endif

}  // namespace dca::studies::mpi
