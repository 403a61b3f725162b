#include "cli/study_display.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

namespace dca::cli {

using nlohmann::json;

std::string minutes(double s) {
  char buf[32];
  if (s < 90)
    std::snprintf(buf, sizeof buf, "%.0f s", s);
  else if (s < 5400)
    std::snprintf(buf, sizeof buf, "%.1f min", s / 60);
  else
    std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  return buf;
}

studies::StudyProgressFn study_progress(const std::string& name, bool enabled,
                                        const std::string& db) {
  if (!enabled) return {};
  const bool tty = isatty(fileno(stderr));
  auto last = std::make_shared<double>(-1e9);
  auto first = std::make_shared<bool>(true);
  return [name, db, tty, last, first](const studies::StudyProgress& p) {
    // The runner reports once before any run: the plan is made.
    if (*first && !db.empty())
      std::fprintf(stderr, "[study %s] %zu runs planned, database %s\n", name.c_str(), p.total,
                   db.c_str());
    *first = false;
    if (!tty && p.wall_s - *last < 10.0 && p.done < p.total) return;
    *last = p.wall_s;
    std::string running;
    for (const auto& r : p.running) {
      char b[40];
      std::snprintf(b, sizeof b, " #%zu %.0f%%", r.index + 1, 100 * std::min(r.fraction, 1.0));
      running += b;
    }
    // A distributed study: each worker rank's run (or idle / lost) instead.
    if (!p.workers.empty()) {
      running = "  workers";
      for (const auto& w : p.workers) {
        char b[48];
        if (w.lost)
          std::snprintf(b, sizeof b, " %d:lost", w.rank);
        else if (w.run < 0)
          std::snprintf(b, sizeof b, " %d:idle", w.rank);
        else
          std::snprintf(b, sizeof b, " %d:#%ld %.0f%%", w.rank, w.run + 1,
                        100 * std::min(w.fraction, 1.0));
        running += b;
      }
    }
    std::fprintf(stderr, "%s[study %s] runs %zu/%zu (%zu reused, %zu failed)%s%s  %s elapsed%s%s%s",
                 tty ? "\r" : "", name.c_str(), p.done, p.total, p.reused, p.failed,
                 running.empty() || !p.workers.empty() ? "" : "  running", running.c_str(),
                 minutes(p.wall_s).c_str(), p.eta_s >= 0 ? ", ETA " : "",
                 p.eta_s >= 0 ? minutes(p.eta_s).c_str() : "", tty ? "      " : "\n");
    std::fflush(stderr);
  };
}

void end_progress_line(bool enabled) {
  if (enabled && isatty(fileno(stderr))) std::fputc('\n', stderr);
}

void study_finished(const studies::StudyOutcome& o, bool enabled) {
  if (!enabled) return;
  end_progress_line(true);
  std::fprintf(stderr, "[study %s] %s\n", o.plan.spec.name.c_str(), o.report.parallel.how.c_str());
}

std::string point_text(const json& point) {
  std::string s;
  for (auto it = point.begin(); it != point.end(); ++it) {
    // "forces.pair_force.alpha2/forces.pair_force.alpha1" -> "alpha2/alpha1"
    std::string k, key = it.key();
    for (std::size_t s0 = 0, e; s0 <= key.size(); s0 = e + 1) {
      e = std::min(key.find('/', s0), key.size());
      const std::string part = key.substr(s0, e - s0);
      if (!k.empty()) k += '/';
      k += part.substr(part.rfind('.') == std::string::npos ? 0 : part.rfind('.') + 1);
    }
    if (!s.empty()) s += ' ';
    char num[32];
    if (it->is_number()) std::snprintf(num, sizeof num, "%.4g", it->get<double>());
    s += k + '=' + (it->is_string() ? it->get<std::string>() : it->is_number() ? num : it->dump());
  }
  return s;
}

std::string headline(const core::RunResult& r) {
  char buf[96];
  auto has = [&](const char* k) { return r.summary.count(k) && std::isfinite(r.summary.at(k)); };
  if (has("theta_d"))
    std::snprintf(buf, sizeof buf, "theta_d %.2f deg (+- %.2f), Ca %.3g", r.summary.at("theta_d"),
                  has("theta_d_stderr") ? r.summary.at("theta_d_stderr") : NAN,
                  has("ca") ? r.summary.at("ca") : NAN);
  else if (has("theta_s"))
    std::snprintf(buf, sizeof buf, "theta_s %.2f deg", r.summary.at("theta_s"));
  else if (has("gamma"))
    std::snprintf(buf, sizeof buf, "gamma %.4g N/m", r.summary.at("gamma"));
  else if (has("slip_length_measured"))
    std::snprintf(buf, sizeof buf, "slip %.3g m", r.summary.at("slip_length_measured"));
  else
    return "";
  return buf;
}

}  // namespace dca::cli
