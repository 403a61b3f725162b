// Stop rule for a statistically steady signal: the mean over the last window and
// the mean over the window before it differ by less than rel_tol (relative), the
// last window's standard deviation is below rel_std of its mean (two windows can
// match in mean while the signal still swings), the run is past t_min, and the
// shape error over the last window stays below its bound.
#pragma once

#include <cmath>
#include <deque>

#include "core/scene.hpp"

namespace dca::core {

class SteadySignal {
 public:
  explicit SteadySignal(const SteadySpec& spec) : spec_(spec) {}

  void add(double t, double value, double shape_error) { hist_.push_back({t, value, shape_error}); }

  bool steady() const {
    if (hist_.empty()) return false;
    const double t = hist_.back().t;
    if (t < spec_.t_min || t < 2 * spec_.window) return false;
    const Stats last = stats(t - spec_.window, t),
                prev = stats(t - 2 * spec_.window, t - spec_.window);
    if (last.n < 3 || prev.n < 3) return false;
    return std::abs(last.mean - prev.mean) <= spec_.rel_tol * std::abs(last.mean) &&
           last.std <= spec_.rel_std * std::abs(last.mean) &&
           last.shape_max <= spec_.max_shape_error;
  }

  struct Stats {
    double mean = 0, std = 0, shape_max = 0;
    int n = 0;
  };
  // Samples with t0 < t <= t1.
  Stats stats(double t0, double t1) const {
    Stats s;
    double sum = 0, sum2 = 0;
    for (const auto& e : hist_)
      if (e.t > t0 && e.t <= t1) {
        sum += e.v;
        sum2 += e.v * e.v;
        s.shape_max = std::max(s.shape_max, e.shape);
        ++s.n;
      }
    if (s.n) {
      s.mean = sum / s.n;
      s.std = std::sqrt(std::max(0.0, sum2 / s.n - s.mean * s.mean));
    }
    return s;
  }

 private:
  struct Entry {
    double t, v, shape;
  };
  SteadySpec spec_;
  std::deque<Entry> hist_;
};

}  // namespace dca::core
