// The ETA of a study's progress line (studies/study_runner.hpp, estimate_eta):
// runs of one study differ in cost by orders of magnitude, so a running run
// is timed by its own rate, not by the mean of the runs before it.
#include <catch2/catch.hpp>

#include "studies/study_runner.hpp"

using dca::studies::estimate_eta;

TEST_CASE("Study progress: the ETA times a running run by its own rate", "[study]") {
  // Two runs of 20 s done; the last, slower one is 35 % through after 100 s.
  // (The mean of the finished runs would say 13 s.)
  CHECK(estimate_eta({{0.35, 100.0}}, 0, 20.0, 1) == Approx(100.0 * 0.65 / 0.35));
  // Below 5 % a run's rate means little: the mean less its elapsed time.
  CHECK(estimate_eta({{0.01, 3.0}}, 0, 10.0, 1) == Approx(7.0));
  CHECK(estimate_eta({{0.01, 30.0}}, 0, 10.0, 1) == 0.0);
  // Queued runs at the mean, the work shared over the jobs.
  CHECK(estimate_eta({{0.5, 10.0}, {0.5, 10.0}}, 4, 10.0, 2) == Approx((10 + 10 + 40) / 2.0));
  // Never less than the longest running rest, however many jobs.
  CHECK(estimate_eta({{0.1, 10.0}}, 0, 1.0, 8) == Approx(90.0));
  // A fraction past 1 (a run beyond its expected end) has no rest left.
  CHECK(estimate_eta({{1.2, 10.0}}, 0, -1, 1) == 0.0);
}

TEST_CASE("Study progress: no ETA before anything gives one", "[study]") {
  CHECK(estimate_eta({}, 3, -1, 2) == -1);             // nothing finished or running
  CHECK(estimate_eta({{0.02, 5.0}}, 0, -1, 1) == -1);  // too early in the only run
  CHECK(estimate_eta({{0.5, 5.0}}, 1, -1, 1) == -1);   // a queued run, no mean yet
  CHECK(estimate_eta({{0.5, 5.0}}, 0, -1, 1) == Approx(5.0));
  CHECK(estimate_eta({}, 0, 12.0, 1) == 0.0);
}
