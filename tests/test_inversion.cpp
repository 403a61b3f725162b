// Inversion for eta* (calibration/inversion) on an analytic stand-in model, and
// the lab CSV reader's errors (calibration/lab_curve).
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <string>

#include "calibration/correlations.hpp"
#include "calibration/inversion.hpp"
#include "calibration/lab_curve.hpp"
#include "db/store.hpp"
#include "studies/eta_star_inversion.hpp"
#include "studies/inversion_study.hpp"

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
    const auto r = invert_parameter(lab, stand_in, 0.0, 0.01);
    CHECK(r.value == Approx(truth).epsilon(0.01));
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
  const auto r = invert_parameter(lab, stand_in, 0.0, 0.01);
  CHECK(r.at_bound);
  CHECK(r.value == Approx(0.01).epsilon(1e-4));
  CHECK_THROWS(invert_parameter({}, stand_in, 0, 1));
  CHECK_THROWS(invert_parameter(lab, stand_in, 0.01, 0.0));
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
  CHECK(invert_parameter(lab, model, 0, 0.01).value == Approx(0.005).epsilon(1e-3));
}

namespace {
// The refinement's stand-in for a simulated sweep at one eta*: a power law
// whose ln A is not linear in eta* (A = 0.5 + 400 eta*), so a surrogate that
// interpolates ln A between far-apart eta* is wrong in between.
dca::studies::FitNode simulated_node(double e) {
  return {e, 0.5 + 400 * e, 0.5 + 20 * e, 69.53, 1e-4};
}
double truth_theta(double ca, double e) {
  return dca::studies::surrogate_theta({simulated_node(e)}, ca, e, "advancing");
}
std::vector<LabPoint> truth_lab(double e) {
  std::vector<LabPoint> lab;
  for (int k = 0; k < 10; ++k) {
    const double ca = 2e-4 * std::pow(500, k / 9.0);
    lab.push_back({ca, truth_theta(ca, e), 0.5, "advancing"});
  }
  return lab;
}
int g_simulations = 0;
std::optional<dca::studies::FitNode> simulate(double e, std::string&) {
  ++g_simulations;
  return simulated_node(e);
}
}  // namespace

TEST_CASE("Refinement: simulations where the surrogate is uncertain recover eta* to 1 %",
          "[inversion]") {
  using namespace dca::studies;
  for (double truth : {0.0025, 0.004, 0.0071}) {
    const auto lab = truth_lab(truth);
    const std::vector<FitNode> start{simulated_node(0), simulated_node(0.01)};
    // The two-node surrogate alone misses by far more than 1 %.
    const auto coarse = invert_surrogate(lab, start, "advancing");
    CHECK(std::abs(coarse.value - truth) > 0.1 * truth);
    g_simulations = 0;
    RefineOptions opt;
    opt.max_simulations = 8;
    opt.value_lo = 0;
    opt.value_hi = 0.01;
    const auto r = refine_inversion(lab, start, "advancing", simulate, opt);
    INFO("truth " << truth << ": " << r.steps.size() << " simulations, " << r.stop_reason);
    CHECK(r.inv.value == Approx(truth).epsilon(0.01));
    CHECK(g_simulations == static_cast<int>(r.steps.size()));
    // Measured: 4 simulations each (the surrogate is smooth across nodes, so
    // each step lands close to the answer).
    CHECK(r.steps.size() >= 1);
    CHECK(r.steps.size() <= 5);
    CHECK(r.steps.front().reason.find("uncertain") == 0);
    CHECK(r.nodes.size() == 2 + r.steps.size());
    CHECK_THAT(r.stop_reason, !Catch::Contains("cap"));
    // The verification is a simulated node at the answer, and it fits.
    REQUIRE(r.node_at_best);
    CHECK(r.node_at_best_misfit < 0.05);
  }
}

TEST_CASE("Refinement: a best eta* on the edge of the data extends the sweep", "[inversion]") {
  using namespace dca::studies;
  const auto lab = truth_lab(0.006);
  const std::vector<FitNode> start{simulated_node(0.001), simulated_node(0.002)};
  CHECK(invert_surrogate(lab, start, "advancing").at_bound);
  RefineOptions opt;
  opt.max_simulations = 8;
  opt.value_lo = 0;
  opt.value_hi = 0.01;
  const auto r = refine_inversion(lab, start, "advancing", simulate, opt);
  INFO(r.stop_reason);
  REQUIRE(r.steps.size() >= 2);
  CHECK(r.steps[0].reason.find("outside the data") == 0);
  CHECK(r.steps[0].value == Approx(0.004));  // eta* at least doubles
  CHECK(r.inv.value == Approx(0.006).epsilon(0.01));
  // Below the lowest simulated eta*, down to the allowed bound.
  const auto low =
      refine_inversion(truth_lab(0.0005), {simulated_node(0.002), simulated_node(0.004)},
                       "advancing", simulate, opt);
  CHECK(low.steps[0].value == Approx(0.0));
  CHECK(low.inv.value == Approx(0.0005).epsilon(0.01));
}

TEST_CASE("Refinement: an exact surrogate is confirmed by one simulation", "[inversion]") {
  using namespace dca::studies;
  // ln A and B linear in eta*: the interpolation is exact, the first
  // simulation at the best eta* agrees with the prediction.
  auto node = [](double e) {
    return FitNode{e, 0.5 * std::exp(220 * e), 0.5 + 20 * e, 69.53, 1e-4};
  };
  std::vector<LabPoint> lab;
  for (int k = 0; k < 10; ++k) {
    const double ca = 2e-4 * std::pow(500, k / 9.0);
    lab.push_back({ca, surrogate_theta({node(0.0042)}, ca, 0.0042, "advancing"), 0.5, ""});
  }
  int n = 0;
  const SimulateAt sim = [&](double e, std::string&) {
    ++n;
    return std::optional<FitNode>(node(e));
  };
  RefineOptions opt;
  opt.value_hi = 0.01;
  const auto r = refine_inversion(lab, {node(0), node(0.01)}, "advancing", sim, opt);
  CHECK(n == 1);
  CHECK_THAT(r.stop_reason, Catch::Contains("confirmed"));
  CHECK(r.inv.value == Approx(0.0042).epsilon(1e-3));
  CHECK(r.steps[0].simulated_misfit < 1e-6);
}

TEST_CASE("Refinement: the cap, a failed simulation and bad bounds", "[inversion]") {
  using namespace dca::studies;
  const auto lab = truth_lab(0.004);
  const std::vector<FitNode> start{simulated_node(0), simulated_node(0.01)};
  RefineOptions opt;
  opt.value_hi = 0.01;
  opt.max_simulations = 1;
  const auto capped = refine_inversion(lab, start, "advancing", simulate, opt);
  CHECK(capped.steps.size() == 1);
  CHECK_THAT(capped.stop_reason, Catch::Contains("cap of 1"));
  opt.max_simulations = 0;
  const auto none = refine_inversion(lab, start, "advancing", simulate, opt);
  CHECK(none.steps.empty());
  CHECK(none.inv.value == Approx(invert_surrogate(lab, start, "advancing").value));
  opt.max_simulations = 4;
  const SimulateAt fails = [](double, std::string& err) {
    err = "run 3 unstable";
    return std::optional<FitNode>();
  };
  const auto failed = refine_inversion(lab, start, "advancing", fails, opt);
  REQUIRE(failed.steps.size() == 1);
  CHECK(std::isnan(failed.steps[0].simulated_misfit));
  CHECK_THAT(failed.stop_reason, Catch::Contains("failed: run 3 unstable"));
  CHECK(failed.nodes.size() == 2);
  opt.value_hi = 0.005;  // does not contain the fitted 0.01
  CHECK_THROWS_WITH(refine_inversion(lab, start, "advancing", simulate, opt),
                    Catch::Contains("must contain the fitted values"));
  CHECK_THROWS(refine_inversion(lab, {start[0]}, "advancing", simulate, opt));
}

TEST_CASE("Surrogate: through three or more fits it is smooth, monotone and exact at the nodes",
          "[inversion]") {
  using dca::studies::FitNode;
  using dca::studies::surrogate_theta;
  std::vector<FitNode> nodes;
  for (double e : {0.0, 0.002, 0.003, 0.009}) nodes.push_back(simulated_node(e));
  const double ca = 1e-2;
  for (const auto& n : nodes)
    CHECK(surrogate_theta(nodes, ca, n.value, "advancing") ==
          Approx(truth_theta(ca, n.value)).epsilon(1e-12));
  // With B fixed, theta_d follows ln A alone, which rises from node to node:
  // the interpolation rises everywhere between (monotone, no overshoot).
  std::vector<FitNode> a_only = nodes;
  for (auto& n : a_only) n.B = 0.5;
  double prev = surrogate_theta(a_only, ca, 0, "advancing");
  for (int k = 1; k <= 900; ++k) {
    const double th = surrogate_theta(a_only, ca, k * 1e-5, "advancing");
    CHECK(th > prev);
    prev = th;
  }
  // No jump in slope at a node (the misfit has no kink there).
  for (double e : {0.002, 0.003}) {
    const double d = 1e-7;
    const double left =
        surrogate_theta(nodes, ca, e, "advancing") - surrogate_theta(nodes, ca, e - d, "advancing");
    const double right =
        surrogate_theta(nodes, ca, e + d, "advancing") - surrogate_theta(nodes, ca, e, "advancing");
    CHECK(right == Approx(left).epsilon(1e-3));
  }
  // Between far-apart nodes it is closer to the truth than linear interpolation.
  const std::vector<FitNode> two{nodes[0], nodes[3]};
  const double e = 0.006, want = truth_theta(ca, e);
  CHECK(std::abs(surrogate_theta(nodes, ca, e, "advancing") - want) <
        std::abs(surrogate_theta(two, ca, e, "advancing") - want));
}

TEST_CASE("Surrogate: stored fits give nodes in zeta; a store mixing eta* and zeta is refused",
          "[inversion]") {
  using namespace dca::studies;
  namespace fs = std::filesystem;
  const fs::path db = fs::temp_directory_path() / "dca_test_inversion_zeta.db";
  fs::remove(db);
  dca::db::Store store(db.string());
  auto put = [&](double eta_star, double zeta, double A) {
    dca::db::ResultRecord r;
    r.kind = "power_law";
    r.result_json = nlohmann::json{
        {"eta_star", eta_star},
        {"zeta", zeta},
        {"direction", "advancing"},
        {"A", A},
        {"B", 0.6},
        {"theta_s", 69.5},
        {"ca_lo", 1e-3},
        {"ca_hi", 2e-2}}.dump();
    store.store_fit(r);
  };
  put(0, 0, 1.0), put(0, 1.2, 3.0), put(0, 0.6, 2.0);
  const auto z = surrogate_nodes(store, "advancing", std::nullopt, invert_param("zeta"));
  REQUIRE(z.size() == 3);
  CHECK(z[0].value == 0.0);  // sorted by zeta
  CHECK(z[1].value == 0.6);
  CHECK(z[1].A == 2.0);
  CHECK(z[2].zeta == 1.2);
  CHECK(z[2].ca_hi == 2e-2);
  // The same fits seen as an eta* family differ in zeta: refused, not collapsed.
  CHECK_THROWS_WITH(surrogate_nodes(store, "advancing", std::nullopt, invert_param("eta_star")),
                    Catch::Contains("differ in zeta") && Catch::Contains("--study"));
  put(0.003, 0.6, 2.5);
  CHECK_THROWS_WITH(surrogate_nodes(store, "advancing", std::nullopt, invert_param("zeta")),
                    Catch::Contains("differ in eta_star"));
  CHECK_THROWS_WITH(invert_param("slip"), Catch::Contains("eta_star, slip_length, zeta"));

  // Inverting the zeta family (by study) for a curve drawn from it at zeta = 0.9;
  // a lab curve outside the fitted Ca range is refused.
  store.database().exec("DELETE FROM fits;");
  put(0, 0, 1.0), put(0, 0.6, 2.0), put(0, 1.2, 3.0);
  const auto nodes = surrogate_nodes(store, "advancing", std::nullopt, invert_param("zeta"));
  const fs::path csv = fs::temp_directory_path() / "dca_test_inversion_zeta.csv";
  auto write_lab = [&](double ca0) {
    std::ofstream o(csv);
    o << "ca,theta_d\n";
    for (int k = 0; k < 6; ++k) {
      const double ca = ca0 * std::pow(10.0, k / 5.0);
      const double th = surrogate_theta(nodes, ca, 0.9, "advancing");
      o << ca << "," << (std::isfinite(th) ? th : 120.0) << "\n";
    }
  };
  InversionRequest req;
  req.target = csv.string();
  req.param = "zeta";
  write_lab(2e-3);
  const auto out = invert_lab_curve(store, req);
  CHECK(out.result["param"] == "zeta");
  CHECK(out.result["zeta"].get<double>() == Approx(0.9).epsilon(1e-3));
  CHECK(out.result["slip_length"].is_null());
  CHECK(out.result["ca_coverage"]["extrapolated"] == false);
  write_lab(0.1);  // Ca 0.1 .. 1, the fits 1e-3 .. 2e-2
  CHECK_THROWS_WITH(invert_lab_curve(store, req),
                    Catch::Contains("--target") && Catch::Contains("outside the fitted runs"));
  fs::remove(db), fs::remove(csv);
}
