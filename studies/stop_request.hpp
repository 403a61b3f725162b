// A request to stop a study early (Ctrl-C, SIGTERM, a Python KeyboardInterrupt):
// no new run starts; a run in flight finishes if its own rate says it will
// within `grace_s` of the request, and is abandoned otherwise (not stored, so
// a rerun of the same study runs it). Every run that ended is stored as
// usual, so the same command resumes.
#pragma once

#include <atomic>

namespace dca::studies {

class StopRequest {
 public:
  // Async-signal-safe: a lock-free store, callable from a signal handler.
  void request(int signal) noexcept { signal_.store(signal, std::memory_order_relaxed); }
  bool requested() const noexcept { return signal_.load(std::memory_order_relaxed) != 0; }
  // The signal that asked (SIGINT, SIGTERM), or -1 for a caller's request.
  int signal() const noexcept { return signal_.load(std::memory_order_relaxed); }
  double grace_s = 5;

 private:
  std::atomic<int> signal_{0};
  static_assert(std::atomic<int>::is_always_lock_free);
};

}  // namespace dca::studies
