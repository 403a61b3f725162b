// The capillary tube (issue "Dynamic contact angle"): the meniscus probe on a
// known arc, the substrate's motion, the autocorrelated standard error, and a
// short run in each direction.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "core/errors.hpp"
#include "core/probes/tube_probe.hpp"
#include "core/scene_io/scene_json.hpp"
#include "core/simulation.hpp"
#include "core/stats.hpp"

using namespace dca::core;

namespace {

// Columns of liquid particles between walls at x = 0 and x = w, each topped by
// a particle exactly on the meniscus arc of angle theta (the slit's circle of
// radius w / (2 |cos theta|), centred on the midline).
Particles<2> slit_meniscus(double theta_deg, double L0, int columns, double y_line) {
  Particles<2> p;
  const double w = columns * L0, th = theta_deg * std::numbers::pi / 180;
  const double R = w / (2 * std::abs(std::cos(th)));
  const double xc = w / 2;
  // Contact line at y_line; theta < 90: concave, centre above.
  const double yc = y_line + (theta_deg < 90 ? 1 : -1) * R * std::sin(th);
  for (int c = 0; c < columns; ++c) {
    const double x = (c + 0.5) * L0;
    const double dy = std::sqrt(R * R - (x - xc) * (x - xc));
    const double ytop = theta_deg < 90 ? yc - dy : yc + dy;
    for (double y = ytop; y > 0; y -= L0) p.add({x, y}, {0, 0}, 1.0, Phase::liquid);
  }
  return p;
}

Scene tube(std::vector<std::string> sets) {
  return load_scene(DCA_SOURCE_DIR "/scenes/capillary_tube.json", sets);
}

}  // namespace

TEST_CASE("TubeProbe: a slit meniscus of known angle is measured back", "[tube]") {
  const double L0 = 2.5e-5;
  for (double theta : {30.0, 60.0, 75.0, 110.0, 140.0}) {
    const Particles<2> p = slit_meniscus(theta, L0, 48, 2e-3);
    const TubeMeasurement m =
        measure_tube(p, with_defaults<TubeProbeSpec>(), L0, 0.0, 48 * L0, 9 * L0);
    INFO("theta " << theta << " error " << m.error);
    REQUIRE(m.ok);
    CHECK(m.theta_left == Approx(theta).margin(0.5));
    CHECK(m.theta_right == Approx(theta).margin(0.5));
    // The near-wall fits see the same circle on a short arc.
    CHECK(m.local_left == Approx(theta).margin(1.0));
    CHECK(m.local_right == Approx(theta).margin(1.0));
    // The near-wall slope is the arc's at 2.5 L0 from each wall (three
    // equally spaced points on a circle: its chord over columns 1 to 3).
    const double w = 48 * L0, th = theta * std::numbers::pi / 180;
    const double R = w / (2 * std::abs(std::cos(th))), d = w / 2 - 2.5 * L0;
    const double arc = (theta < 90 ? -1 : 1) * d / std::sqrt(R * R - d * d);
    CHECK(m.near_slope_left == Approx(arc).margin(0.01));
    CHECK(m.near_slope_right == Approx(arc).margin(0.01));
    CHECK(m.y_contact_left == Approx(2e-3).margin(0.05 * L0));
    CHECK(m.y_contact_right == Approx(2e-3).margin(0.05 * L0));
  }
  // Too narrow for a fit beyond the forces' reach: an error, not a number.
  const Particles<2> p = slit_meniscus(60, L0, 20, 2e-3);
  const TubeMeasurement m =
      measure_tube(p, with_defaults<TubeProbeSpec>(), L0, 0.0, 20 * L0, 9 * L0);
  CHECK_FALSE(m.ok);
  CHECK_FALSE(m.error.empty());
}

TEST_CASE("MeanError: autocorrelation inflates the standard error", "[stats]") {
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> iid(20000), ar(20000);
  double x = 0;
  const double phi = 0.8;
  for (std::size_t i = 0; i < iid.size(); ++i) {
    iid[i] = g(rng);
    x = phi * x + g(rng);
    ar[i] = x;
  }
  const MeanError a = mean_error_autocorrelated(iid);
  CHECK(a.tau == Approx(1.0).margin(0.1));
  CHECK(a.std_error == Approx(1.0 / std::sqrt(20000.0)).epsilon(0.1));
  // AR(1): tau = (1 + phi) / (1 - phi) = 9.
  const MeanError b = mean_error_autocorrelated(ar);
  CHECK(b.tau == Approx(9.0).epsilon(0.25));
  CHECK(b.std_error > 2.5 * b.stddev / std::sqrt(20000.0));
  CHECK(std::isnan(mean_error_autocorrelated({}).mean));
}

TEST_CASE("Substrate: rests, ramps, then moves at its speed; receding starts raised", "[tube]") {
  for (const char* dir : {"advancing", "receding"}) {
    const Scene s = tube({"substrate.speed=0.1", std::string("direction=") + dir,
                          "substrate.settle=2e-5", "substrate.ramp=0", "time.t_max=6e-5"});
    Simulation<2> sim(s);
    const auto& p = sim.particles();
    auto substrate_y = [&] {  // lowest particle of block 2 (ids after the two walls)
      double y = 1e9;
      for (std::size_t i = 0; i < p.size(); ++i)
        if (p.id[i] >= 2 * 10 * 160 && p.id[i] < 2 * 10 * 160 + 48 * 10) y = std::min(y, p.x[i][1]);
      return y;
    };
    const double y0 = substrate_y();
    CHECK(y0 == Approx(std::string(dir) == "receding" ? 1.2e-3 + 1.25e-5 : 1.25e-5));
    while (sim.time() < 2e-5 - 1e-12) REQUIRE(sim.step());
    CHECK(substrate_y() == Approx(y0).margin(1e-12));
    const double t1 = sim.time();
    for (int k = 0; k < 3; ++k) REQUIRE(sim.step());
    const double sign = std::string(dir) == "advancing" ? 1 : -1;
    CHECK(substrate_y() - y0 == Approx(sign * 0.1 * (sim.time() - t1)).epsilon(1e-9));
  }
}

TEST_CASE("Substrate: bad input names the field", "[tube][errors]") {
  auto err = [](std::vector<std::string> sets) {
    try {
      tube(sets);
    } catch (const SceneError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(err({"direction=up"}).find("/substrate/direction") != std::string::npos);
  CHECK(err({"substrate.block=3"}).find("/substrate/block") != std::string::npos);
  CHECK(err({"substrate.speed=-1"}).find("/substrate/speed") != std::string::npos);
  CHECK(err({"substrate.travel=0"}).find("/substrate/travel") != std::string::npos);
  CHECK(err({"probes.tube.gamma=0"}).find("/probes/tube/gamma") != std::string::npos);
}

// CI-sized: 0.3 ms at rest, 0.15 mm of travel at 0.13 m/s (~1.5 ms, ~300 steps).
TEST_CASE("CapillaryTube: a short run in each direction gives finite samples", "[tube][physics]") {
  for (const char* dir : {"advancing", "receding"}) {
    const Scene s =
        tube({"substrate.speed=0.13", std::string("direction=") + dir, "substrate.settle=3e-4",
              "substrate.ramp=0", "substrate.travel=1.5e-4", "probes.tube.skip_travel=0",
              "probes.tube.speed_window=5e-4", "probes.tube.speed_tol=10"});
    Simulation<2> sim(s);
    const RunResult r = sim.run();
    INFO(dir << ": " << r.detail);
    REQUIRE(r.reason == Termination::time_limit);
    CHECK(r.t == Approx(3e-4 + 1.5e-4 / 0.13).margin(2 * sim.dt()));
    REQUIRE(r.summary.at("samples") >= 3);
    const double th = r.summary.at("theta_d");
    CHECK(std::isfinite(th));
    CHECK(th > 0);
    CHECK(th < 180);
    CHECK(std::isfinite(r.summary.at("theta_d_stderr")));
    CHECK(r.summary.at("ca") > 0);
    CHECK(std::isfinite(r.summary.at("ca")));
    CHECK(r.summary.at("eta_star") == 0.003);
    CHECK(std::isfinite(r.summary.at("film_height")));
    // The near-wall angle comes from the mean slope: an angle, with its error.
    CHECK(r.summary.at("theta_near") > 0);
    CHECK(r.summary.at("theta_near") < 180);
    CHECK(std::isfinite(r.summary.at("theta_near_stderr")));
  }
}
