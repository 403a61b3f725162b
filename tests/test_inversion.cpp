// Inversion for eta* (calibration/inversion) on an analytic stand-in model, and
// the lab CSV reader's errors (calibration/lab_curve).
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "calibration/correlations.hpp"
#include "calibration/inversion.hpp"
#include "calibration/lab_curve.hpp"
#include "studies/eta_star_inversion.hpp"

using namespace dca::calibration;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
// A stand-in for the SPH surrogate: A grows linearly with eta*, B fixed.
double stand_in(double ca, double eta_star) {
  const double ts = 69.53, A = 0.5 + 400 * eta_star, B = 0.5;
  const double c = std::cos(ts * kDeg) - A * std::pow(ca, B);
  return c >= -1 ? std::acos(c) / kDeg : std::nan("");
}
}  // namespace

TEST_CASE("Inversion: recovers a known eta* from the stand-in model to 1 %", "[inversion]") {
  for (double truth : {0.0015, 0.004, 0.0071}) {
    std::vector<LabPoint> lab;
    for (int k = 0; k < 10; ++k) {
      const double ca = 1e-4 * std::pow(1e3, k / 9.0);
      lab.push_back({ca, stand_in(ca, truth), 0.5, "advancing"});
    }
    const auto r = invert_eta_star(lab, stand_in, 0.0, 0.01);
    CHECK(r.eta_star == Approx(truth).epsilon(0.01));
    CHECK(r.misfit < 1e-6);
    CHECK(r.lo <= truth);
    CHECK(r.hi >= truth);
    CHECK(r.hi - r.lo < 0.2 * truth);
    CHECK_FALSE(r.at_bound);
  }
}

TEST_CASE("Inversion: a target beyond the model's range ends at the bound and says so",
          "[inversion]") {
  std::vector<LabPoint> lab;
  for (int k = 0; k < 6; ++k) {
    const double ca = 1e-3 * std::pow(10, k / 5.0);
    lab.push_back({ca, stand_in(ca, 0.02), 0, ""});
  }
  const auto r = invert_eta_star(lab, stand_in, 0.0, 0.01);
  CHECK(r.at_bound);
  CHECK(r.eta_star == Approx(0.01).epsilon(1e-4));
  CHECK_THROWS(invert_eta_star({}, stand_in, 0, 1));
  CHECK_THROWS(invert_eta_star(lab, stand_in, 0.01, 0.0));
}

TEST_CASE("Inversion: the surrogate interpolates stored fits between their eta*", "[inversion]") {
  using dca::studies::FitNode;
  const std::vector<FitNode> nodes{{0.0, 0.5, 0.5, 69.53, 1e-4}, {0.01, 4.5, 0.5, 69.53, 1e-4}};
  // ln A is linear in eta*: halfway is the geometric mean, here A = 1.5.
  const double want = std::acos(std::cos(69.53 * kDeg) - 1.5 * std::sqrt(1e-2)) / kDeg;
  CHECK(dca::studies::surrogate_theta(nodes, 1e-2, 0.005, "advancing") == Approx(want));
  CHECK(dca::studies::surrogate_theta(nodes, 1e-5, 0.005, "advancing") == Approx(69.53));
  CHECK(std::isnan(dca::studies::surrogate_theta(nodes, 1e-2, 0.02, "advancing")));
  CHECK(dca::studies::surrogate_theta(nodes, 1e-2, 0.005, "receding") < 69.53);
}

TEST_CASE("LabCurve: reads ca or speed, direction and sigma; bad files give the line",
          "[inversion]") {
  const auto ok = parse_lab_curve(
      "# Bracke\nca,theta_d,sigma,direction\n1e-3,72.5,0.5,advancing\n"
      "\n2e-3, 74.0 ,0.5,advancing\n",
      "lab.csv");
  REQUIRE(ok.size() == 2);
  CHECK(ok[1].theta_d == 74.0);
  CHECK(ok[1].sigma == 0.5);
  const auto sp = parse_lab_curve("speed,theta_d\n0.01,70\n", "s.csv", 0.04, 0.28);
  CHECK(sp[0].ca == Approx(0.04 * 0.01 / 0.28));
  auto err = [](const std::string& text) {
    try {
      parse_lab_curve(text, "lab.csv");
    } catch (const LabCurveError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK_THAT(err(""), Catch::Contains("empty file"));
  CHECK_THAT(err("ca,theta\n1e-3,70\n"),
             Catch::Contains("lab.csv:1") && Catch::Contains("unknown column 'theta'"));
  CHECK_THAT(err("ca,sigma\n1e-3,1\n"), Catch::Contains("missing column theta_d"));
  CHECK_THAT(err("ca,theta_d\n1e-3,70\n2e-3,abc\n"),
             Catch::Contains("lab.csv:3") && Catch::Contains("'abc'"));
  CHECK_THAT(err("ca,theta_d\n1e-3,190\n"),
             Catch::Contains("lab.csv:2") && Catch::Contains("(0, 180)"));
  CHECK_THAT(err("ca,theta_d\n0,70\n"), Catch::Contains("must be > 0"));
  CHECK_THAT(err("ca,theta_d\n1e-3\n"), Catch::Contains("1 cells, the header has 2"));
  CHECK_THAT(err("speed,theta_d\n0.01,70\n"), Catch::Contains("needs eta"));
  CHECK_THAT(err("ca,theta_d,direction\n1e-3,70,sideways\n"),
             Catch::Contains("allowed advancing, receding"));
  CHECK_THAT(err("ca,theta_d\n"), Catch::Contains("no data rows"));
  CHECK_THROWS_WITH(read_lab_curve("/nonexistent.csv"), Catch::Contains("cannot open"));
}

TEST_CASE("Inversion: a lab curve from the Bracke correlation inverts on a Bracke-shaped model",
          "[inversion]") {
  // A model whose normalised law is x = k Ca^0.5 with k = 400 eta*: Bracke's
  // x = 2 Ca^0.5 is eta* = 0.005.
  auto model = [](double ca, double e) { return theta_from_x(400 * e * std::sqrt(ca), 69.53); };
  std::vector<LabPoint> lab;
  for (int k = 0; k < 8; ++k) {
    const double ca = 1e-4 * std::pow(100, k / 7.0);
    lab.push_back({ca, bracke_1989(ca, 69.53), 0, "advancing"});
  }
  CHECK(invert_eta_star(lab, model, 0, 0.01).eta_star == Approx(0.005).epsilon(1e-3));
}
