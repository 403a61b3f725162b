// dca report: the store's figures and tables as a static HTML page. The C++
// side writes the data only it has (engine identity, the empirical
// correlations of calibration/correlations) to report_data.json; the drawing
// is reports/report.py (matplotlib), which reads the store itself.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "calibration/correlations.hpp"
#include "cli/verbs.hpp"
#include "core/version.hpp"
#include "db/store.hpp"

extern char** environ;

using nlohmann::json;

namespace dca::cli {
namespace {

struct ReportArgs {
  std::string db, out = "report";
};

// The normalised left side x = (cos theta_s - cos theta_d) / (1 + cos theta_s)
// of a correlation's angle: Jiang, Bracke and Seebergh-Berg are functions of
// Ca alone in this form, so one curve serves every theta_s.
json normalised(double theta_d, double theta_s) {
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  if (!std::isfinite(theta_d)) return nullptr;
  const double cs = std::cos(theta_s * kDeg);
  return (cs - std::cos(theta_d * kDeg)) / (1 + cs);
}

json report_data(const std::string& db) {
  constexpr double theta_s = 69.53, cox_ln = 10.0;  // the paper's Fig. 11 angle
  json ca = json::array(), jx = json::array(), bx = json::array(), sx = json::array(),
       cx = json::array();
  for (int k = 0; k < 81; ++k) {
    const double c = 1e-5 * std::pow(1e4, k / 80.0);
    ca.push_back(c);
    jx.push_back(normalised(calibration::jiang_1979(c, theta_s), theta_s));
    bx.push_back(normalised(calibration::bracke_1989(c, theta_s), theta_s));
    sx.push_back(normalised(calibration::seebergh_berg_1992(c, theta_s), theta_s));
    cx.push_back(normalised(calibration::cox_voinov(c, theta_s, cox_ln), theta_s));
  }
  return {{"engine", {{"version", core::version()}, {"git_hash", core::git_hash()}}},
          {"generated", db::utc_now()},
          {"db", db},
          {"correlations",
           {{"theta_s", theta_s},
            {"cox_voinov_ln_L_over_Ls", cox_ln},
            {"ca", ca},
            {"jiang_x", jx},
            {"bracke_x", bx},
            {"seebergh_berg_x", sx},
            {"cox_voinov_x", cx}}}};
}

std::string python() {
  if (const char* p = std::getenv("DCA_PYTHON"); p && *p) return p;
  // Debian's interpreter, where python3-matplotlib and numpy are installed; a
  // python3 earlier on PATH (a virtual environment) may lack them.
  return std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
}

std::string script() {
  if (const char* p = std::getenv("DCA_REPORT_SCRIPT"); p && *p) return p;
  return std::string(DCA_SOURCE_DIR) + "/reports/report.py";
}

int run_process(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (const int rc = posix_spawnp(&pid, argv[0], nullptr, nullptr, argv.data(), environ); rc != 0)
    throw std::runtime_error("cannot start '" + args[0] + "': " + std::strerror(rc) +
                             " (set DCA_PYTHON to a python3 with matplotlib)");
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw std::runtime_error("waiting for the report script failed");
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  throw std::runtime_error("the report script was killed by signal " +
                           std::to_string(WTERMSIG(status)));
}

}  // namespace

int cmd_report(const std::string& db_path, const std::string& out_dir, const Common& c) {
  if (!std::filesystem::is_regular_file(db_path))
    throw std::invalid_argument("--db: '" + db_path + "' does not exist or is not a file");
  if (out_dir.empty()) throw std::invalid_argument("--out: empty");
  const std::string sc = script();
  if (!std::filesystem::exists(sc))
    throw std::invalid_argument("the report script '" + sc +
                                "' is missing (set DCA_REPORT_SCRIPT to reports/report.py)");
  std::filesystem::create_directories(out_dir);
  const std::string data = (std::filesystem::path(out_dir) / "report_data.json").string();
  {
    std::ofstream f(data);
    f << report_data(db_path).dump(1) << "\n";
    f.close();  // a full disk shows at the flush
    if (!f) throw std::runtime_error("cannot write '" + data + "'");
  }
  std::vector<std::string> args{python(), sc, "--db", db_path, "--out", out_dir, "--data", data};
  if (c.quiet) args.push_back("--quiet");  // the script prints the summary line
  return run_process(args);
}

Verb add_report(CLI::App& app, Common& c) {
  auto a = std::make_shared<ReportArgs>();
  auto* rep = app.add_subcommand(
      "report", "figures and tables of a store as a static HTML page (matplotlib)");
  rep->add_option("--db", a->db, "SQLite store")->required();
  rep->add_option("--out", a->out, "folder for index.html and figures/")->capture_default_str();
  add_common(rep, c);
  return {rep, [a, &c] { return cmd_report(a->db, a->out, c); }};
}

}  // namespace dca::cli
