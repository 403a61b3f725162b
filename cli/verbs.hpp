// The dca verbs, one file each; main.cpp wires them to the command line.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace dca::studies {
struct StudySpec;
class RemoteExecutor;
}  // namespace dca::studies

namespace dca::cli {

struct Common {
  bool json_out = false, quiet = false;
  unsigned threads = 0;
};

int cmd_run(const std::string& path, const std::vector<std::string>& sets,
            const std::string& samples_csv, const std::string& gamma_from, const Common& c);
// gamma at alpha1, interpolated between the points of a surface-tension
// calibration's --out JSON; throws std::invalid_argument outside their range.
double gamma_from_calibration(const std::string& path, double alpha1);
int cmd_calibrate_gamma(const std::string& scene_path, std::vector<double> alpha1,
                        const std::vector<std::string>& sets, std::optional<double> target,
                        const std::string& out, const std::string& db_path, const Common& c);
int cmd_calibrate_theta(const std::string& scene_path, std::vector<double> alpha2,
                        std::optional<double> alpha1, const std::string& alpha1_from,
                        const std::vector<std::string>& sets, std::optional<double> target,
                        const std::string& out, const std::string& db_path, const Common& c);
int cmd_force_profile(const std::string& path, const std::vector<std::string>& sets,
                      const Common& c);
int cmd_params(const Common& c);

// Plans and (unless plan_only) runs a study against the store at db_path;
// returns the summary JSON, printing the table when `print` and not --json.
// `remote`: the MPI dispatcher of a distributed study (rank 0), else null.
nlohmann::json run_study_spec(const dca::studies::StudySpec& spec, const std::string& db_path,
                              bool plan_only, int jobs, const Common& c, bool print,
                              dca::studies::RemoteExecutor* remote = nullptr);
int cmd_study(const std::string& spec_path, const std::string& db_path, bool plan_only, int jobs,
              double worker_timeout_s, const Common& c);
struct FitArgs {
  std::string db, study, form = "plain", space = "linear";
  std::optional<double> eta_star, theta_s_adv, theta_s_rec;
  double ca_min = 1e-4, huber = 0, sigma_floor = 0.8;
};
int cmd_fit(const FitArgs& a, const Common& c);
int cmd_correlations(double theta_s, const std::string& range, int points, double cox_ln,
                     const Common& c);
struct InvertArgs {
  std::string target, db, study, param = "eta_star", direction = "advancing", verify;
  std::optional<double> eta, gamma, eta_star_max;
  int refine = 0;
};
int cmd_invert(const InvertArgs& a, const Common& c);
int cmd_report(const std::string& db_path, const std::string& out_dir, const Common& c);
int cmd_export(const std::string& db_path, const std::string& table, const std::string& format,
               const std::string& study, const std::string& out, const Common& c);

struct BenchOptions {
  std::string scene = "all";  // droplet, tube or all
  std::vector<double> sizes{1e3, 1e4, 1e5, 1e6};
  std::vector<unsigned> threads{1, 2};
  int repeats = 5;
  double min_time = 0.3;  // seconds of steps per timing
  std::string precision = "double";
  int cells_per_radius = 2;
  std::string out;  // JSON file with the machine and build beside the rows
};
int cmd_bench(const BenchOptions& o, const Common& c);

struct SelftestArgs {
  bool hard = false, list = false, quick = false;
  std::vector<std::string> cases;
  double time_scale = 1.0;
  std::string scenes_dir;
};
int cmd_selftest(const SelftestArgs& a, const Common& c);

}  // namespace dca::cli
