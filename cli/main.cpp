// dca: the command-line front end. Each verb prints a short table, or with
// --json one JSON object on stdout; progress goes to stderr.
#include <CLI/CLI.hpp>
#include <iostream>
#include <string>

#include "cli/verbs.hpp"
#include "core/errors.hpp"
#include "studies/mpi_study.hpp"

using dca::cli::Common;

int main(int argc, char** argv) {
  CLI::App app{
      "dca: dynamic contact angle studies with a modified SPH model (Bao et al., "
      "arXiv:1804.02770)"};
  app.require_subcommand(1);
  Common c;
  auto add_common = [&](CLI::App* sub) {
    sub->add_flag("--json", c.json_out, "print one JSON object on stdout instead of a table");
    sub->add_flag("-q,--quiet", c.quiet, "no progress on stderr");
    sub->add_option("--threads", c.threads, "OpenMP threads (0 = all)")
        ->check(CLI::Range(0u, 1024u));
  };

  std::string scene_path;
  std::vector<std::string> sets;
  auto* run = app.add_subcommand("run", "run one scene and print its measured quantities");
  run->add_option("scene", scene_path, "scene JSON file")->required()->check(CLI::ExistingFile);
  run->add_option("--set", sets, "override a scene value: key.path=value (repeatable)");
  std::string samples_csv;
  run->add_option("--samples", samples_csv, "write every probe sample to this CSV file");
  std::string gamma_from;
  run->add_option("--gamma-from", gamma_from,
                  "tube probe: gamma for Ca from a surface-tension calibration's --out JSON, "
                  "interpolated at the scene's alpha1")
      ->check(CLI::ExistingFile);
  add_common(run);

  auto* cal =
      app.add_subcommand("calibrate", "calibrate a force parameter against a measured property");
  cal->require_subcommand(1);
  auto* st = cal->add_subcommand("surface-tension",
                                 "alpha1 -> gamma with the free droplet (Young-Laplace)");
  std::vector<double> alpha1;
  std::optional<double> target;
  bool quick = false;
  std::string out, st_scene;
  st->add_option("--scene", st_scene, "free-droplet scene (default scenes/free_droplet.json)")
      ->check(CLI::ExistingFile);
  st->add_flag("--quick", quick,
               "coarser droplet (30 x 30 particles, scenes/free_droplet_quick.json)");
  st->add_option("--alpha1", alpha1,
                 "alpha1 values in J (default: the paper's 7 from 2e-5 to 5.5e-4)")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  st->add_option("--target-gamma", target, "report the alpha1 that gives this gamma (N/m)")
      ->check(CLI::PositiveNumber);
  st->add_option("--set", sets, "override a scene value: key.path=value (repeatable)");
  st->add_option("--out", out, "also write the points and fit to this file (.csv or .json)");
  std::string cal_db;
  st->add_option("--db", cal_db,
                 "run as a study in this SQLite store: reuse stored runs, store runs and the "
                 "calibration");
  add_common(st);

  auto* ca = cal->add_subcommand("contact-angle",
                                 "alpha2 -> static contact angle with the sessile droplet");
  std::vector<double> alpha2;
  std::optional<double> ca_alpha1, target_theta;
  std::string ca_scene, alpha1_from, ca_out;
  bool ca_quick = false;
  ca->add_option("--scene", ca_scene, "sessile-droplet scene (default scenes/sessile_droplet.json)")
      ->check(CLI::ExistingFile);
  ca->add_flag("--quick", ca_quick, "small droplet (scenes/sessile_droplet_quick.json)");
  ca->add_option("--alpha2", alpha2, "alpha2 values in J (default 0.3 ... 0.9 of alpha1)")
      ->delimiter(',')
      ->check(CLI::NonNegativeNumber);
  ca->add_option("--alpha1", ca_alpha1, "alpha1 in J (default: the scene's)")
      ->check(CLI::PositiveNumber);
  ca->add_option("--alpha1-from", alpha1_from,
                 "take alpha1 from a surface-tension calibration's --out JSON")
      ->check(CLI::ExistingFile);
  ca->add_option("--target-theta", target_theta, "report the alpha2 that gives this angle (deg)")
      ->check(CLI::Range(0.0, 180.0));
  ca->add_option("--set", sets, "override a scene value: key.path=value (repeatable)");
  ca->add_option("--out", ca_out, "also write the points and fit to this JSON file");
  ca->add_option("--db", cal_db,
                 "run as a study in this SQLite store; without --alpha1/--alpha1-from, alpha1 "
                 "comes from the store's surface-tension calibration");
  add_common(ca);

  std::string spec_path, db_path = "dca.db";
  bool plan_only = false;
  int jobs = 0;
  auto* study = app.add_subcommand(
      "study", "plan and run a study spec: reuse stored runs, run the rest, store everything");
  study->add_option("spec", spec_path, "study spec JSON (e.g. studies/presets/quick.json)")
      ->required()
      ->check(CLI::ExistingFile);
  study->add_option("--db", db_path, "SQLite store (created if absent)")->capture_default_str();
  study->add_option("--jobs", jobs, "runs at a time (0 = one per core while runs remain)")
      ->check(CLI::Range(0, 256));
  study->add_flag("--plan", plan_only,
                  "list the planned runs and whether each is stored; run nothing");
  double worker_timeout = 600;
  study
      ->add_option("--worker-timeout", worker_timeout,
                   "under mpirun --enable-recovery: seconds of silence after which a worker "
                   "rank is lost and its run goes to another")
      ->check(CLI::Range(1.0, 1e7))
      ->capture_default_str();
  add_common(study);

  dca::cli::FitArgs fa;
  auto* fit = app.add_subcommand(
      "fit",
      "fit |cos theta_d - cos theta_s| = A Ca^B to the stored tube runs, per eta* and direction");
  fit->add_option("--db", fa.db, "SQLite store")->required();
  fit->add_option("--study", fa.study, "only this study's runs (by name; default: all tube runs)");
  fit->add_option("--eta-star", fa.eta_star, "only runs at this eta* (Pa s)");
  fit->add_option("--theta-s-adv", fa.theta_s_adv,
                  "quasi-static advancing angle, deg (default: the slowest advancing run)");
  fit->add_option("--theta-s-rec", fa.theta_s_rec,
                  "quasi-static receding angle, deg (default: the slowest receding run)");
  fit->add_option("--form", fa.form, "plain or normalised (divided by 1 + cos theta_s)")
      ->capture_default_str();
  fit->add_option("--space", fa.space,
                  "linear (weighted by the angles' standard errors) or log (log-log)")
      ->capture_default_str();
  fit->add_option("--ca-min", fa.ca_min,
                  "leave out runs below this Ca (rate-independent; the paper: 1e-4)")
      ->capture_default_str();
  fit->add_option("--sigma-floor", fa.sigma_floor,
                  "deg added in quadrature to each run's theta_d standard error (run-to-run "
                  "scatter: README, cut-off ties)")
      ->capture_default_str();
  fit->add_option("--huber", fa.huber, "Huber loss scale in residual units (0 = least squares)")
      ->capture_default_str();
  add_common(fit);

  double corr_theta = 0, cox_ln = 10;
  std::string corr_range = "1e-5:1e-1";
  int corr_points = 9;
  auto* corr = app.add_subcommand(
      "correlations", "theta_d from the Jiang, Bracke, Seebergh-Berg and Cox-Voinov correlations");
  corr->add_option("--theta-s", corr_theta, "static angle, degrees")->required();
  corr->add_option("--ca", corr_range, "Ca range LO:HI (log-spaced)")->capture_default_str();
  corr->add_option("--points", corr_points, "number of Ca values")->capture_default_str();
  corr->add_option("--cox-ln", cox_ln, "ln(L/Ls) of the Cox-Voinov law")->capture_default_str();
  add_common(corr);

  dca::cli::InvertArgs ia;
  auto* inv = app.add_subcommand(
      "invert", "find the eta* (or slip length) whose theta_d(Ca) best matches a lab curve");
  inv->add_option("--target", ia.target, "lab CSV: ca (or speed), theta_d, [direction], [sigma]")
      ->required();
  inv->add_option("--db", ia.db, "SQLite store holding power-law fits (dca fit)")->required();
  inv->add_option("--study", ia.study, "use only the fits of this study");
  inv->add_option("--param", ia.param, "eta_star or slip_length (reported through Eq. 18)")
      ->capture_default_str();
  inv->add_option("--direction", ia.direction, "advancing or receding")->capture_default_str();
  inv->add_option("--eta", ia.eta, "viscosity for a speed column, Pa s");
  inv->add_option("--gamma", ia.gamma, "surface tension for a speed column, N/m");
  inv->add_option("--verify", ia.verify,
                  "sweep spec over Ca: rerun at the best eta* (through the study manager) and "
                  "compare; also the sweep that --refine simulates");
  inv->add_option("--refine", ia.refine,
                  "simulate up to N new eta* where the surrogate is uncertain or outside its "
                  "data (0 .. 20; needs --verify)")
      ->capture_default_str();
  inv->add_option("--eta-star-max", ia.eta_star_max,
                  "largest eta* refinement may simulate, Pa s (default: twice the largest fitted)");
  add_common(inv);

  std::string ex_table = "samples", ex_format = "csv", ex_study, ex_out;
  auto* exp = app.add_subcommand("export", "write a table of the store as CSV or JSON");
  exp->add_option("--db", db_path, "SQLite store")->required();
  exp->add_option("--table", ex_table, "studies, runs, study_runs, samples, calibrations or fits")
      ->capture_default_str();
  exp->add_option("--format", ex_format, "csv or json")->capture_default_str();
  exp->add_option("--study", ex_study, "only the rows of this study (by name)");
  exp->add_option("--out", ex_out, "write to this file instead of stdout");
  add_common(exp);

  std::string rep_out = "report";
  auto* rep = app.add_subcommand(
      "report", "figures and tables of a store as a static HTML page (matplotlib)");
  rep->add_option("--db", db_path, "SQLite store")->required();
  rep->add_option("--out", rep_out, "folder for index.html and figures/")->capture_default_str();
  add_common(rep);

  std::string fp_scene;
  auto* fpc = app.add_subcommand("force-profile",
                                 "tabulate a scene's pair force F(r) and its mean-field values");
  fpc->add_option("scene", fp_scene, "scene JSON file")->required()->check(CLI::ExistingFile);
  fpc->add_option("--set", sets, "override a scene value: key.path=value (repeatable)");
  add_common(fpc);

  auto* prm =
      app.add_subcommand("params", "list every scene parameter: unit, default, allowed range");
  add_common(prm);

  dca::cli::BenchOptions bo;
  auto* bench = app.add_subcommand(
      "bench", "time whole steps of the engine (droplet, tube) over particle counts and threads");
  bench->add_option("--scene", bo.scene, "droplet, tube or all")->capture_default_str();
  bench->add_option("--sizes", bo.sizes, "target particle counts")
      ->delimiter(',')
      ->capture_default_str();
  bench->add_option("--threads-list", bo.threads, "thread counts")
      ->delimiter(',')
      ->capture_default_str();
  bench->add_option("--repeats", bo.repeats, "timings per point (the median is reported)")
      ->capture_default_str();
  bench->add_option("--min-time", bo.min_time, "seconds of steps in one timing")
      ->capture_default_str();
  bench->add_option("--precision", bo.precision, "pair loops in double or float")
      ->capture_default_str();
  bench->add_option("--cells-per-radius", bo.cells_per_radius, "neighbour cells per radius (1, 2)")
      ->capture_default_str();
  bench->add_option("--out", bo.out, "also write the rows, machine and build to this JSON file");
  add_common(bench);

  dca::cli::SelftestArgs sa;
  auto* self = app.add_subcommand(
      "selftest", "the hard-case stability suite: edge-of-range scenes held to expectations");
  self->add_flag("--hard", sa.hard, "run the stability suite (short time limits, a few minutes)");
  self->add_flag("--list", sa.list, "list the cases and their expectations");
  self->add_flag("--quick", sa.quick,
                 "only the cases marked quick (seconds each; what ctest runs)");
  self->add_option("--case", sa.cases, "run only these cases (repeatable)");
  self->add_option("--time-scale", sa.time_scale, "multiply each case's simulated time")
      ->capture_default_str();
  self->add_option("--scenes", sa.scenes_dir, "folder of the scene files (default: the source's)")
      ->check(CLI::ExistingDirectory);
  add_common(self);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    // Under mpirun only a study is split across the ranks; anything else would
    // run P times over.
    if (dca::studies::mpi::launched_size() > 1 && !*study)
      throw std::invalid_argument(
          "started by mpirun with " + std::to_string(dca::studies::mpi::launched_size()) +
          " ranks: only 'dca study' runs distributed; start other verbs without mpirun");
    if (*run) return dca::cli::cmd_run(scene_path, sets, samples_csv, gamma_from, c);
    if (*ca) {
      if (ca_alpha1 && !alpha1_from.empty())
        throw std::invalid_argument("--alpha1 and --alpha1-from exclude each other");
      if (ca_scene.empty())
        ca_scene = std::string(DCA_SOURCE_DIR) + (ca_quick ? "/scenes/sessile_droplet_quick.json"
                                                           : "/scenes/sessile_droplet.json");
      else if (ca_quick)
        throw std::invalid_argument("--quick and --scene exclude each other");
      return dca::cli::cmd_calibrate_theta(ca_scene, alpha2, ca_alpha1, alpha1_from, sets,
                                           target_theta, ca_out, cal_db, c);
    }
    if (*fpc) return dca::cli::cmd_force_profile(fp_scene, sets, c);
    if (*prm) return dca::cli::cmd_params(c);
    if (*study) return dca::cli::cmd_study(spec_path, db_path, plan_only, jobs, worker_timeout, c);
    if (*inv) return dca::cli::cmd_invert(ia, c);
    if (*fit) return dca::cli::cmd_fit(fa, c);
    if (*corr) return dca::cli::cmd_correlations(corr_theta, corr_range, corr_points, cox_ln, c);
    if (*exp) return dca::cli::cmd_export(db_path, ex_table, ex_format, ex_study, ex_out, c);
    if (*rep) return dca::cli::cmd_report(db_path, rep_out, c);
    if (*bench) return dca::cli::cmd_bench(bo, c);
    if (*self) return dca::cli::cmd_selftest(sa, c);
    if (*st) {
      if (st_scene.empty())
        st_scene = std::string(DCA_SOURCE_DIR) +
                   (quick ? "/scenes/free_droplet_quick.json" : "/scenes/free_droplet.json");
      else if (quick)
        throw std::invalid_argument("--quick and --scene exclude each other");
      return dca::cli::cmd_calibrate_gamma(st_scene, alpha1, sets, target, out, cal_db, c);
    }
  } catch (const dca::core::SceneError& e) {
    std::cerr << "dca: scene error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "dca: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
