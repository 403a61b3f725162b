// Inversion for several levers and both directions at once
// (studies/multi_inversion.hpp) on stored fits of an analytic family, and the
// fit levers a tube scene gives (studies/tube_fits.hpp).
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>

#include "calibration/inversion.hpp"
#include "calibration/pchip.hpp"
#include "db/store.hpp"
#include "studies/inversion_study.hpp"
#include "studies/multi_inversion.hpp"
#include "studies/tube_fits.hpp"

using namespace dca::studies;
namespace fs = std::filesystem;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

// ln A linear in zeta and the slip length, differently advancing and
// receding, so that both are identified only by the two curves together; a
// monotone cubic reproduces linear data, so the surrogate is this family.
double family_A(const std::string& dir, double zeta, double slip) {
  return dir == "advancing" ? std::exp(1.5 * zeta - 4000 * slip)
                            : 0.8 * std::exp(0.5 * zeta + 6000 * slip);
}
double family_theta(const std::string& dir, double ca, double zeta, double slip) {
  const double ts = dir == "advancing" ? 70.0 : 60.0;
  const double y = family_A(dir, zeta, slip) * std::pow(ca, 0.6);
  const double c = std::cos(ts * kDeg) + (dir == "advancing" ? -y : y);
  return std::acos(c) / kDeg;
}

struct Family {
  fs::path db = fs::temp_directory_path() / "dca_test_multi_inversion.db";
  fs::path csv = fs::temp_directory_path() / "dca_test_multi_inversion.csv";
  Family() { fs::remove(db); }
  ~Family() { fs::remove(db), fs::remove(csv); }
  void put(dca::db::Store& store, const std::string& dir, double zeta, double slip,
           double theta_a = 75, const std::string& study = "") {
    dca::db::ResultRecord r;
    r.kind = "power_law";
    r.result_json = nlohmann::json{
        {"eta_star", 0.0},
        {"zeta", zeta},
        {"slip_length", slip},
        {"theta_a", theta_a},
        {"direction", dir},
        {"A", family_A(dir, zeta, slip)},
        {"B", 0.6},
        {"theta_s", dir == "advancing" ? 70.0 : 60.0},
        {"ca_lo", 1e-3},
        {"ca_hi", 3e-2},
        {"study",
         study}}.dump();
    store.store_fit(r);
  }
  // Each slip length its own study, as a grid swept in parts.
  void grid(dca::db::Store& store) {
    for (const char* dir : {"advancing", "receding"})
      for (double z : {0.0, 0.6, 1.2})
        for (double s : {0.0, 5e-5}) put(store, dir, z, s, 75, s > 0 ? "slip" : "no_slip");
  }
  void lab(double zeta, double slip, bool with_direction = true, double ca0 = 2e-3) {
    std::ofstream o(csv);
    o << (with_direction ? "ca,theta_d,sigma,direction\n" : "ca,theta_d,sigma\n");
    for (const char* dir : {"advancing", "receding"})
      for (int k = 0; k < 6; ++k) {
        const double ca = ca0 * std::pow(10.0, k / 5.0);
        const double th = family_theta(dir, ca, zeta, slip);
        o << ca << "," << (std::isfinite(th) ? th : 120.0) << ",0.5";
        o << (with_direction ? std::string(",") + dir : std::string()) << "\n";
      }
  }
};

}  // namespace

TEST_CASE("pchip: linear data are reproduced, a single node is constant", "[inversion]") {
  const std::vector<double> x{0, 1, 3}, y{1, 3, 7};
  for (double v : {0.0, 0.4, 1.0, 2.2, 3.0}) {
    const auto [k, f] = dca::calibration::pchip_interval(x, v);
    CHECK(dca::calibration::pchip(x, y, k, f) == Approx(1 + 2 * v));
  }
  CHECK(dca::calibration::pchip({2.0}, {5.0}, 0, 0.3) == 5.0);
}

TEST_CASE("Grid inversion: zeta and slip length from advancing and receding curves together",
          "[inversion]") {
  Family fam;
  dca::db::Store store(fam.db.string());
  fam.grid(store);
  fam.lab(0.9, 3e-5);
  InversionRequest req;
  req.target = fam.csv.string();
  req.direction = "both";
  req.params = {"zeta", "slip_length"};
  const auto out = invert_lab_curve(store, req);
  const auto& j = out.result;
  CHECK(out.grid);
  CHECK(j["param"] == "zeta+slip_length");
  CHECK(j["points"] == 12);
  CHECK(j["values"]["zeta"].get<double>() == Approx(0.9).epsilon(1e-3));
  CHECK(j["values"]["slip_length"].get<double>() == Approx(3e-5).epsilon(1e-2));
  CHECK(j["misfit"].get<double>() < 1e-6);
  CHECK(j["at_bound"] == false);
  CHECK(j["held"]["eta_star"] == 0.0);
  CHECK(j["held"]["theta_a"] == 75.0);
  const auto iz = j["interval"]["zeta"], is = j["interval"]["slip_length"];
  CHECK(iz[0].get<double>() < 0.9);
  CHECK(iz[1].get<double>() > 0.9);
  CHECK(is[0].get<double>() < 3e-5);
  CHECK(is[1].get<double>() > 3e-5);
  CHECK(j["profiles"]["zeta"]["x"].size() == 41);
  CHECK(j["curves"]["receding"]["theta_d"].size() == 60);
  CHECK(j["fit_id"].get<std::int64_t>() > 0);
  req.study = "no_slip,slip";  // the grid's two parts named
  CHECK(invert_lab_curve(store, req).result["values"]["zeta"].get<double>() ==
        Approx(0.9).epsilon(1e-3));
  req.study = "no_slip";
  CHECK_THROWS_WITH(invert_lab_curve(store, req), Catch::Contains("one value of slip_length"));
  req.study.clear();

  // One direction alone leaves zeta and the slip length traded off along a
  // line (ln A = 1.5 zeta - 4000 slip): the slip length's profile is flat
  // across the fitted range, and its interval says so.
  req.direction = "advancing";
  const auto one = invert_lab_curve(store, req);
  const auto w = one.result["interval"]["slip_length"];
  CHECK(one.result["points"] == 6);
  CHECK(w[0].get<double>() == 0.0);
  CHECK(w[1].get<double>() == Approx(5e-5));
  CHECK(is[1].get<double>() - is[0].get<double>() < 0.5 * 5e-5);

  // A truth beyond the fitted zeta ends at the bound and says so.
  fam.lab(1.6, 2e-5);
  req.direction = "both";
  const auto far = invert_lab_curve(store, req);
  CHECK(far.result["at_bound"] == true);
  CHECK(far.result["at_bound_params"]["zeta"] == true);
  CHECK(far.result["values"]["zeta"].get<double>() == Approx(1.2));
}

TEST_CASE("Grid inversion: a missing grid point, a mixed family, bad requests are refused",
          "[inversion]") {
  Family fam;
  dca::db::Store store(fam.db.string());
  for (const char* dir : {"advancing", "receding"})
    for (double z : {0.0, 0.6, 1.2})
      for (double s : {0.0, 5e-5})
        if (!(std::string(dir) == "receding" && z == 1.2 && s == 5e-5)) fam.put(store, dir, z, s);
  fam.lab(0.9, 3e-5);
  InversionRequest req;
  req.target = fam.csv.string();
  req.direction = "both";
  req.params = {"zeta", "slip_length"};
  CHECK_THROWS_WITH(invert_lab_curve(store, req),
                    Catch::Contains("no receding fit at zeta = 1.2, slip_length = 5e-05") &&
                        Catch::Contains("tensor grid"));
  fam.put(store, "receding", 1.2, 5e-5);
  fam.put(store, "advancing", 0.6, 0.0, 80);  // another pinning window in the family
  CHECK_THROWS_WITH(invert_lab_curve(store, req),
                    Catch::Contains("differ in theta_a") && Catch::Contains("--param"));
  store.database().exec("DELETE FROM fits;");
  fam.grid(store);
  req.refine = 2;
  CHECK_THROWS_WITH(invert_lab_curve(store, req), Catch::Contains("--refine"));
  req.refine = 0;
  req.params = {"zeta", "zeta"};
  CHECK_THROWS_WITH(invert_lab_curve(store, req), Catch::Contains("given twice"));
  req.params = {"zeta", "theta_r"};
  CHECK_THROWS_WITH(invert_lab_curve(store, req), Catch::Contains("has no theta_r"));
  req.params = {"zeta", "slip_length"};
  fam.lab(0.9, 3e-5, false);
  CHECK_THROWS_WITH(invert_lab_curve(store, req), Catch::Contains("needs a direction column"));
  fam.lab(0.9, 3e-5, true, 0.1);  // Ca 0.1 .. 1, the fits 1e-3 .. 3e-2
  CHECK_THROWS_WITH(invert_lab_curve(store, req),
                    Catch::Contains("--target") && Catch::Contains("outside the fitted runs"));
  CHECK_THROWS_WITH(lever("slip"), Catch::Contains("zeta, slip_length, theta_r, theta_a"));
}

TEST_CASE("Fit levers: a tube scene's eta*, zeta, Navier slip length and pinning window",
          "[inversion]") {
  nlohmann::json s = {{"forces",
                       {{"laminar_viscosity", {{"wall", "navier"}, {"slip_length", 5e-5}}},
                        {"contact_line_friction", {{"zeta", 0.6}}},
                        {"contact_line_pinning", {{"theta_r", 65.0}, {"theta_a", 75.0}}}}}};
  auto l = fit_levers(s);
  CHECK(l.at("eta_star") == 0.0);
  CHECK(l.at("zeta") == 0.6);
  CHECK(l.at("slip_length") == 5e-5);
  CHECK(l.at("theta_r") == 65.0);
  CHECK(l.at("theta_a") == 75.0);
  s["forces"].erase("contact_line_pinning");
  s["forces"]["laminar_viscosity"]["wall"] = "no_slip";
  l = fit_levers(s);
  CHECK(l.size() == 2);  // the paper's slip length is eta*'s, not a lever of its own
}

TEST_CASE("Inversion: an exact match without lab sigmas still has an interval", "[inversion]") {
  // A curve the model reproduces exactly: the reduced-chi^2 scale stops at a
  // 0.1 deg rms residual instead of making the interval a point.
  const auto model = [](const dca::calibration::LabPoint& p, const std::vector<double>& x) {
    return 70.0 + x[0] * 1e3 * p.ca + x[1] * 10 * std::sqrt(p.ca);
  };
  std::vector<dca::calibration::LabPoint> lab;
  for (int k = 0; k < 8; ++k) {
    const double ca = 1e-3 * std::pow(20.0, k / 7.0);
    lab.push_back({ca, model({ca, 0, 0, "advancing"}, {0.5, 2.0}), 0.0, "advancing"});
  }
  const auto r = dca::calibration::invert_parameters(lab, model, {0, 0}, {1, 4});
  CHECK(r.value[0] == Approx(0.5).epsilon(1e-3));
  CHECK(r.misfit < 1e-8);
  for (std::size_t k = 0; k < 2; ++k) {
    CHECK(r.lo[k] < r.value[k]);
    CHECK(r.hi[k] > r.value[k]);
  }
}
