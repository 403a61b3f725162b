// The capillary-tube probe (docs/model.md scene 3; Bao et al. Sec. 3.2): samples
// measure_tube (tube_probe.hpp), the meniscus angle on each wall and the
// contact line's speed; keeps the "stable" samples (tube_probe.hpp); stops on
// its own rule (stop_stderr, stop_window); its summary is theta_d with its
// autocorrelated standard error, Ca and the film height over the kept samples.
#include "core/probes/tube.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <numbers>
#include <vector>

#include "core/probes/probe.hpp"
#include "core/simulation.hpp"
#include "core/stats.hpp"

namespace dca::core {
namespace {

// a b - c d, rounded as the run loop rounded it before the probes were
// classes (results stay bit for bit): GCC contracts a b - c d to an FMA where
// the target has one (in C++ even with -std=c++20), and which product it
// fused changed with the code around it.
inline double mul_sub(double a, double b, double c, double d) {
#ifdef __FMA__
  return std::fma(a, b, -(c * d));
#else
  return a * b - c * d;
#endif
}

template <int Dim>
class TubeProbe final : public Probe<Dim> {
 public:
  TubeProbe(const Scene& scene, const TubeProbeSpec& spec)
      : spec_(spec),
        eta_(scene.material.eta),
        v_sub_(scene.substrate ? scene.substrate->speed : 0.0),
        settle_(scene.substrate ? scene.substrate->settle : 0.0) {}
  long every() const override { return static_cast<long>(spec_.every); }

  // The contact-line speed on each wall is the least-squares slope of its
  // height over the samples of the last speed_window.
  void sample(Simulation<Dim>& sim, Sample& s) override {
    const TubeMeasurement m = sim.measure_tube();
    const double t = s.t;
    double vl = kNan, vr = kNan;
    if (m.ok) {
      contacts_.push_back({t, m.y_contact_left, m.y_contact_right});
      while (!contacts_.empty() && contacts_.front().t < t - spec_.speed_window - 1e-15)
        contacts_.pop_front();
      vl = slope([](const Contact& c) { return c.yl; });
      vr = slope([](const Contact& c) { return c.yr; });
    }
    // The contact lines the contact-line friction follows: how many, and their
    // mean upward speed relative to the walls (NaN without the friction or history).
    double cl_up = kNan;
    int cl_n = 0;
    {
      double sum = 0;
      int with_speed = 0;
      for (const auto& l : sim.contact_lines().lines()) {
        ++cl_n;
        if (l.has_speed) sum += l.v * l.tangent[1], ++with_speed;
      }
      if (with_speed > 0) cl_up = sum / with_speed;
    }
    const double vt = 0.5 * (vl + vr), travelled = v_sub_ * std::max(0.0, t - settle_);
    const double ca = eta_ * std::abs(vt) / spec_.gamma;
    bool stable = m.ok && t >= settle_;
    if (stable && v_sub_ > 0)
      stable = travelled >= spec_.skip_travel && std::isfinite(vt) &&
               std::abs(std::abs(vl) / v_sub_ - 1) <= spec_.speed_tol &&
               std::abs(std::abs(vr) / v_sub_ - 1) <= spec_.speed_tol;
    if (stable) {
      th_.push_back(m.theta_mean);
      th_t_.push_back(t);
      tl_.push_back(m.theta_left);
      tr_.push_back(m.theta_right);
      // The near-wall angle of the walls whose fit succeeded (NaN where neither did):
      // one failed side must not hide the other.
      loc_.push_back(mean_finite(m.local_left, m.local_right));
      if (v_sub_ > 0) cav_.push_back(ca), vtv_.push_back(vt);
      clv_.push_back(cl_up);  // NaN where no line has a speed yet
      near_.push_back(mean_finite(m.near_slope_left, m.near_slope_right));
      // Liquid on a wall above the fitted contact line: a film (left when receding).
      film_.push_back(
          std::max(m.y_first_left - m.y_contact_left, m.y_first_right - m.y_contact_right));
    }
    s.values = {{"theta_left", m.ok ? m.theta_left : kNan},
                {"theta_right", m.ok ? m.theta_right : kNan},
                {"theta_mean", m.ok ? m.theta_mean : kNan},
                {"local_left", m.local_left},
                {"local_right", m.local_right},
                {"near_left", near_angle(m.near_slope_left)},
                {"near_right", near_angle(m.near_slope_right)},
                {"y_contact_left", m.ok ? m.y_contact_left : kNan},
                {"y_contact_right", m.ok ? m.y_contact_right : kNan},
                {"y_first_left", m.y_first_left},
                {"y_first_right", m.y_first_right},
                {"y_apex", m.ok ? m.y_apex : kNan},
                {"radius", m.ok ? m.radius : kNan},
                {"circle_x", m.ok ? m.circle_x : kNan},
                {"circle_y", m.ok ? m.circle_y : kNan},
                {"x_wall_left", m.x_wall_left},
                {"x_wall_right", m.x_wall_right},
                {"rms", m.ok ? m.rms : kNan},
                {"v_t_left", vl},
                {"v_t_right", vr},
                {"v_t", vt},
                {"ca", ca},
                {"cl_lines", static_cast<double>(cl_n)},
                {"cl_v", cl_up},
                {"travel", travelled},
                {"stable", stable ? 1.0 : 0.0}};
  }

  // theta_d's standard error (autocorrelated) below stop_stderr over enough
  // stable samples, and no drift: the means of the two halves agree within
  // twice their combined standard error.
  bool steady() override {
    const double tol = spec_.stop_stderr;
    const std::size_t n = th_.size();
    if (tol <= 0 || n < static_cast<std::size_t>(spec_.stop_min_samples)) return false;
    // Drift test: the two halves of the stable samples, or the last two
    // windows of stop_window seconds (a slow transient, e.g. a receding
    // meniscus with eta* > 0 relaxing over tens of ms, hides inside halves
    // that span only a few ms).
    std::size_t half = n / 2, first = 0;
    if (const double w = spec_.stop_window; w > 0) {
      if (th_t_.back() - th_t_.front() < 2 * w) return false;
      first = n;
      while (first > 0 && th_t_[first - 1] > th_t_.back() - 2 * w) --first;
      half = first;
      while (half < n && th_t_[half] <= th_t_.back() - w) ++half;
      if (half - first < 4 || n - half < 4) return false;
    }
    const std::vector<double> kept(th_.begin() + first, th_.end());
    if (!(mean_error_autocorrelated(kept).std_error <= tol)) return false;
    steady_from_ = first;
    const std::vector<double> a(th_.begin() + first, th_.begin() + half),
        b(th_.begin() + half, th_.end());
    const MeanError ea = mean_error_autocorrelated(a), eb = mean_error_autocorrelated(b);
    return std::abs(ea.mean - eb.mean) <=
           2.0 * std::sqrt(ea.std_error * ea.std_error + eb.std_error * eb.std_error);
  }

  void summary(RunResult& res) override {
    // A steady stop with stop_window reports the last two windows only.
    const std::size_t k0 = res.reason == Termination::steady ? steady_from_ : 0;
    auto tail = [k0](std::vector<double>& v) {
      if (k0 > 0 && k0 < v.size()) v.erase(v.begin(), v.begin() + static_cast<long>(k0));
    };
    for (auto* v : {&th_, &tl_, &tr_, &cav_, &vtv_, &film_, &loc_, &clv_, &near_}) tail(*v);
    std::vector<double> loc;
    for (const double v : loc_)
      if (std::isfinite(v)) loc.push_back(v);
    const MeanError e = mean_error_autocorrelated(th_);
    res.summary["theta_d"] = e.mean;
    res.summary["theta_d_stderr"] = e.std_error;
    res.summary["theta_d_std"] = e.stddev;
    res.summary["theta_d_tau"] = e.tau;
    res.summary["theta_left"] = mean_error_autocorrelated(tl_).mean;
    res.summary["theta_right"] = mean_error_autocorrelated(tr_).mean;
    res.summary["theta_local"] = loc.empty() ? kNan : mean_error_autocorrelated(loc).mean;
    // The near-wall angle from the mean slope (the mean of the angles would
    // carry the atan's bias from each sample's jumps).
    std::vector<double> near;
    for (const double v : near_)
      if (std::isfinite(v)) near.push_back(v);
    if (!near.empty()) {
      const MeanError s = mean_error_autocorrelated(near);
      res.summary["theta_near"] = near_angle(s.mean);
      res.summary["theta_near_stderr"] =
          s.std_error / (1 + s.mean * s.mean) * 180 / std::numbers::pi;
    }
    // At rest the meniscus angle is the static one.
    if (v_sub_ == 0) res.summary["theta_s"] = e.mean;
    res.summary["samples"] = static_cast<double>(th_.size());
    res.summary["ca"] = cav_.empty() ? 0.0 : mean_error_autocorrelated(cav_).mean;
    res.summary["v_t"] = vtv_.empty() ? 0.0 : mean_error_autocorrelated(vtv_).mean;
    res.summary["substrate_speed"] = v_sub_;
    // The friction's own contact-line speed (only with contact_line_friction).
    std::vector<double> clv;
    for (const double v : clv_)
      if (std::isfinite(v)) clv.push_back(v);
    if (!clv.empty()) res.summary["cl_v"] = mean_error_autocorrelated(clv).mean;
    res.summary["film_height"] = film_.empty() ? kNan : mean_error_autocorrelated(film_).mean;
  }

 private:
  static constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  // The angle through the liquid of an interface of slope dh/dn at the wall.
  static double near_angle(double slope) { return 90 + std::atan(slope) * 180 / std::numbers::pi; }
  static double mean_finite(double a, double b) {
    const bool oka = std::isfinite(a), okb = std::isfinite(b);
    return oka && okb ? 0.5 * (a + b) : (oka ? a : b);
  }
  struct Contact {
    double t, yl, yr;
  };
  template <class Get>
  double slope(Get get) const {
    double st = 0, sy = 0, stt = 0, sty = 0;
    const double n = static_cast<double>(contacts_.size());
    for (const auto& c : contacts_) {
      const double tt = c.t - contacts_.back().t, y = get(c);
      st += tt, sy += y, stt += tt * tt, sty += tt * y;
    }
    const double det = mul_sub(n, stt, st, st);
    return (n >= 3 && det > 0) ? mul_sub(n, sty, st, sy) / det : kNan;
  }

  TubeProbeSpec spec_;
  double eta_, v_sub_, settle_;
  std::deque<Contact> contacts_;  // within speed_window of the last sample
  // The stable samples (th_t_: their times), which the summary averages.
  std::vector<double> th_, th_t_, tl_, tr_, cav_, vtv_, film_, loc_, clv_, near_;
  std::size_t steady_from_ = 0;  // with stop_window: the summary averages from here
};

}  // namespace

template <int Dim>
std::unique_ptr<Probe<Dim>> make_probe(const Scene& scene, const TubeProbeSpec& spec) {
  return std::make_unique<TubeProbe<Dim>>(scene, spec);
}
template std::unique_ptr<Probe<2>> make_probe<2>(const Scene&, const TubeProbeSpec&);

}  // namespace dca::core
