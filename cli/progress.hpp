// Progress lines on stderr for long work: steps, simulated time, rate, ETA.
#pragma once

#include <unistd.h>
#include <cstdio>
#include <string>

#include "core/run_result.hpp"

namespace dca::cli {

class ProgressPrinter {
 public:
  explicit ProgressPrinter(bool enabled) : enabled_(enabled), tty_(isatty(fileno(stderr))) {}
  void set_prefix(std::string p) {
    prefix_ = std::move(p);
    last_line_ = -1e9;
  }
  void operator()(const core::Progress& p) {
    if (!enabled_) return;
    // A log file (not a terminal) gets a line every 10 s instead of a live line.
    if (!tty_ && p.wall_s - last_line_ < 10.0 && p.t < p.t_max) return;
    last_line_ = p.wall_s;
    const double frac = p.t_max > 0 ? p.t / p.t_max : 0;
    // ETA to the time limit: an upper bound, a steady stop comes earlier.
    const double eta = frac > 0 ? p.wall_s * (1 - frac) / frac : 0;
    std::fprintf(stderr,
                 "%s%sstep %ld  t = %.3f ms (%.0f%% of t_max)  %.0f steps/s  ETA <= %.0f s%s",
                 tty_ ? "\r" : "", prefix_.c_str(), p.steps, p.t * 1e3, 100 * frac, p.steps_per_s,
                 eta, tty_ ? "   " : "\n");
    std::fflush(stderr);
  }
  void done() const {
    if (enabled_ && tty_) std::fputc('\n', stderr);
  }

 private:
  bool enabled_, tty_;
  double last_line_ = -1e9;
  std::string prefix_;
};

}  // namespace dca::cli
