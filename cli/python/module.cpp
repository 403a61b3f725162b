// dca._dca: the Python module's compiled half. It calls the same library
// functions as the dca verbs (scene loading, Simulation::run, run_study,
// fit_tube_runs, the correlations, invert_lab_curve) and hands results back
// as JSON text (parsed by dca/__init__.py, so every number keeps the digits
// `dca ... --json` prints) or numpy arrays. Long calls release the GIL.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <map>
#include <numeric>
#include <string>
#include <thread>
#include <vector>

#include "calibration/correlations.hpp"
#include "calibration/lab_curve.hpp"
#include "calibration/power_law_fit.hpp"
#include "core/errors.hpp"
#include "core/physics_version.hpp"
#include "core/scene_io/scene_json.hpp"
#include "core/simulation.hpp"
#include "core/version.hpp"
#include "db/schema.hpp"
#include "db/sqlite_db.hpp"
#include "db/store.hpp"
#include "studies/inversion_study.hpp"
#include "studies/run_json.hpp"
#include "studies/study.hpp"
#include "studies/study_spec.hpp"
#include "studies/tube_fits.hpp"

namespace py = pybind11;
using nlohmann::json;

namespace {

// A scene from a file (source is a path) or from JSON text (is_text), with
// the overrides applied as `dca run --set` applies them.
dca::core::Scene scene_from(const std::string& source, bool is_text,
                            const std::vector<std::string>& overrides) {
  if (!is_text) return dca::core::load_scene(source, overrides);
  json j;
  try {
    j = json::parse(source);
  } catch (const json::exception& e) {
    throw dca::core::SceneError("", std::string("scene is not valid JSON: ") + e.what());
  }
  if (!j.is_object()) throw dca::core::SceneError("/", "a scene must be a JSON object");
  dca::core::check_json_depth(j, "scene");
  for (const auto& o : overrides) dca::core::apply_override(j, o);
  return dca::core::parse_scene(j);
}

std::string resolve_scene(const std::string& source, bool is_text,
                          const std::vector<std::string>& overrides) {
  return dca::core::scene_to_json(scene_from(source, is_text, overrides)).dump();
}

// The engine's progress, on the calling thread: the Python callback (if any)
// with the GIL held, and a check for Ctrl-C, which ends the run with
// KeyboardInterrupt (the run is not stored anywhere, so nothing is lost).
dca::core::ProgressFn progress_bridge(const py::object& callback) {
  return [callback](const dca::core::Progress& p) {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    if (callback.is_none()) return;
    py::dict d;
    d["steps"] = p.steps;
    d["t"] = p.t;
    d["t_max"] = p.t_max;
    d["wall_s"] = p.wall_s;
    d["steps_per_s"] = p.steps_per_s;
    callback(d);
  };
}

template <typename T>
py::array_t<T> to_array(const std::vector<T>& v) {
  py::array_t<T> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

// Every sample value as a column; a key a sample lacks is NaN there.
py::dict samples_columns(const std::vector<dca::core::Sample>& samples) {
  std::vector<std::string> keys;
  std::map<std::string, std::size_t> col;
  for (const auto& s : samples)
    for (const auto& [k, v] : s.values)
      if (col.emplace(k, keys.size()).second) keys.push_back(k);
  const std::size_t n = samples.size();
  std::vector<std::vector<double>> cols(keys.size(), std::vector<double>(n, std::nan("")));
  std::vector<double> t(n);
  std::vector<std::int64_t> step(n);
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = samples[i].t;
    step[i] = samples[i].step;
    for (const auto& [k, v] : samples[i].values) cols[col[k]][i] = v;
  }
  py::dict d;
  d["t"] = to_array(t);
  d["step"] = to_array(step);
  for (std::size_t c = 0; c < keys.size(); ++c) d[keys[c].c_str()] = to_array(cols[c]);
  return d;
}

// The final particle state in particle-id order (the order of the scene's
// blocks, as the store's snapshots and the VTK files keep it).
py::dict particle_arrays(const dca::core::Simulation<2>& sim) {
  const auto& p = sim.particles();
  const std::size_t n = p.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return p.id[a] < p.id[b]; });
  std::vector<double> x(n), y(n), vx(n), vy(n), rho(n), pr(n), m(n);
  std::vector<std::uint32_t> id(n);
  std::vector<std::uint8_t> phase(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = order[k];
    x[k] = p.x[i][0], y[k] = p.x[i][1], vx[k] = p.v[i][0], vy[k] = p.v[i][1];
    rho[k] = p.rho[i], pr[k] = p.p[i], m[k] = p.m[i], id[k] = p.id[i];
    phase[k] = static_cast<std::uint8_t>(p.phase[i]);
  }
  py::dict d;
  d["id"] = to_array(id);
  d["x"] = to_array(x);
  d["y"] = to_array(y);
  d["vx"] = to_array(vx);
  d["vy"] = to_array(vy);
  d["rho"] = to_array(rho);
  d["p"] = to_array(pr);
  d["m"] = to_array(m);
  d["phase"] = to_array(phase);
  return d;
}

// One run: (summary JSON text, samples, particles or None).
py::tuple run_scene(const std::string& source, bool is_text,
                    const std::vector<std::string>& overrides, unsigned threads,
                    const py::object& progress, bool want_particles) {
  dca::core::Scene scene = scene_from(source, is_text, overrides);
  if (threads) scene.threads = threads;
  const auto bridge = progress_bridge(progress);
  std::unique_ptr<dca::core::Simulation<2>> sim;
  dca::core::RunResult r;
  {
    py::gil_scoped_release nogil;
    sim = std::make_unique<dca::core::Simulation<2>>(scene);
    r = sim->run(bridge);
  }
  const std::string summary = dca::studies::run_to_json(scene, r).dump();
  py::object particles = py::none();
  if (want_particles) particles = particle_arrays(*sim);
  return py::make_tuple(summary, samples_columns(r.samples), particles);
}

dca::studies::StudySpec spec_from(const std::string& source, bool is_text,
                                  const std::string& base_dir) {
  if (!is_text) return dca::studies::load_study_spec(source);
  json j;
  try {
    j = json::parse(source);
  } catch (const json::exception& e) {
    throw dca::studies::SpecError(std::string("study spec is not valid JSON: ") + e.what());
  }
  return dca::studies::parse_study_spec(j, base_dir, "study spec");
}

// The study's progress comes from its worker threads; the Python callback
// runs with the GIL, one at a time (the runner holds its lock), and an error
// it raises is kept and raised once the study has stored its runs.
struct StudyCallback {
  py::object fn;
  std::shared_ptr<py::error_already_set> error;
  dca::studies::StudyProgressFn bridge() {
    if (fn.is_none()) return {};
    return [this](const dca::studies::StudyProgress& p) {
      py::gil_scoped_acquire gil;
      if (error) return;
      py::dict d;
      d["total"] = p.total;
      d["done"] = p.done;
      d["reused"] = p.reused;
      d["ran"] = p.ran;
      d["failed"] = p.failed;
      d["running"] = p.running.size();
      d["wall_s"] = p.wall_s;
      d["eta_s"] = p.eta_s;
      try {
        fn(d);
      } catch (py::error_already_set& e) {
        error = std::make_shared<py::error_already_set>(std::move(e));
      }
    };
  }
};

std::string run_study(const std::string& source, bool is_text, const std::string& base_dir,
                      const std::string& db_path, bool plan_only, int jobs, int threads,
                      const py::object& progress) {
  if (!is_text) {
    const json raw = dca::core::read_json_file(source);
    if (dca::studies::is_suite(raw))
      throw dca::studies::SpecError("study spec '" + source +
                                    "' is a suite: run its steps with dca.study one by one, "
                                    "or the whole suite with dca study");
  }
  const auto spec = spec_from(source, is_text, base_dir);
  dca::studies::StudyOptions opt;
  opt.plan_only = plan_only;
  opt.jobs = jobs;
  opt.threads = threads;
  StudyCallback cb{progress, nullptr};
  // The study runs on a thread of its own while this one watches for Ctrl-C
  // (Python's handler only runs on the main thread): the first one asks the
  // study to stop as dca study's SIGINT does, and KeyboardInterrupt is raised
  // once the study has stored what ended.
  dca::studies::StopRequest stop;
  opt.stop = &stop;
  json out;
  std::exception_ptr failure;
  std::atomic<bool> done{false};
  std::unique_ptr<py::error_already_set> interrupt;
  {
    const auto bridge = cb.bridge();
    py::gil_scoped_release nogil;
    std::thread study([&] {
      try {
        dca::db::Store store = dca::db::open_store(db_path);
        const auto o = dca::studies::run_study(spec, store, opt, bridge);
        out = dca::studies::to_json(o, db_path);
      } catch (...) {
        failure = std::current_exception();
      }
      done = true;
    });
    while (!done) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      py::gil_scoped_acquire gil;
      if (!interrupt && PyErr_CheckSignals() != 0) {
        interrupt = std::make_unique<py::error_already_set>();
        stop.request(SIGINT);
      }
    }
    study.join();
  }
  if (interrupt) throw *interrupt;
  if (failure) std::rethrow_exception(failure);
  if (cb.error) throw *cb.error;
  return out.dump();
}

dca::calibration::FitForm form_of(const std::string& s) {
  if (s == "plain") return dca::calibration::FitForm::plain;
  if (s == "normalised") return dca::calibration::FitForm::normalised;
  throw std::invalid_argument("form: '" + s + "'; allowed plain, normalised");
}
dca::calibration::FitSpace space_of(const std::string& s) {
  if (s == "linear") return dca::calibration::FitSpace::linear;
  if (s == "log") return dca::calibration::FitSpace::log;
  throw std::invalid_argument("space: '" + s + "'; allowed linear, log");
}

std::string fit_store(const std::string& db_path, const std::optional<std::string>& study,
                      std::optional<double> eta_star, std::optional<double> theta_s_adv,
                      std::optional<double> theta_s_rec, const std::string& form,
                      const std::string& space, double ca_min, double huber, double sigma_floor) {
  if (!std::filesystem::exists(db_path))
    throw std::invalid_argument("db: '" + db_path + "' does not exist");
  for (const auto& t : {theta_s_adv, theta_s_rec})
    if (t && !(*t > 0 && *t < 180))
      throw std::invalid_argument("theta_s_adv/theta_s_rec: allowed (0, 180) degrees");
  dca::studies::TubeFitOptions o;
  o.study = study;
  o.eta_star = eta_star;
  o.theta_s_advancing = theta_s_adv;
  o.theta_s_receding = theta_s_rec;
  o.fit.form = form_of(form);
  o.fit.space = space_of(space);
  o.fit.ca_min = ca_min;
  o.fit.huber = huber;
  o.fit.sigma_floor = sigma_floor;
  json out = json::array();
  {
    py::gil_scoped_release nogil;
    dca::db::Store store(db_path);
    for (const auto& f : dca::studies::fit_tube_runs(store, o))
      out.push_back(dca::studies::to_json(f));
  }
  return out.dump();
}

py::dict fit_power_law(const std::vector<double>& ca, const std::vector<double>& theta_d,
                       const std::vector<double>& theta_std, double theta_s,
                       const std::string& form, const std::string& space, double ca_min,
                       double huber, double sigma_floor) {
  if (ca.size() != theta_d.size() || (!theta_std.empty() && theta_std.size() != ca.size()))
    throw std::invalid_argument("ca, theta_d and theta_std must have the same length");
  std::vector<dca::calibration::AnglePoint> pts(ca.size());
  for (std::size_t k = 0; k < ca.size(); ++k)
    pts[k] = {ca[k], theta_d[k], theta_std.empty() ? 0.0 : theta_std[k]};
  dca::calibration::PowerLawOptions o;
  o.form = form_of(form);
  o.space = space_of(space);
  o.theta_s = theta_s;
  o.ca_min = ca_min;
  o.huber = huber;
  o.sigma_floor = sigma_floor;
  const auto f = dca::calibration::fit_power_law(pts, o);
  py::dict d;
  d["A"] = f.A, d["B"] = f.B, d["A_stderr"] = f.A_stderr, d["B_stderr"] = f.B_stderr;
  d["cov_AB"] = f.cov_AB, d["cor"] = f.cor, d["rms"] = f.rms, d["n"] = f.n;
  d["left_out"] = f.left_out, d["ca_lo"] = f.ca_lo, d["ca_hi"] = f.ca_hi;
  d["ca_min"] = f.ca_min, d["sigma_floor"] = f.sigma_floor;
  d["form"] = f.form, d["space"] = f.space, d["termination"] = f.termination;
  return d;
}

std::string invert(const std::string& db_path, const std::string& target,
                   const std::vector<std::string>& params, const std::string& direction,
                   const std::string& study, std::optional<double> eta, std::optional<double> gamma,
                   const std::string& verify, int refine, std::optional<double> value_max,
                   int threads) {
  if (params.empty()) throw std::invalid_argument("--param: name at least one lever");
  dca::studies::InversionRequest req;
  req.target = target;
  req.eta = eta;
  req.gamma = gamma;
  req.study = study;
  req.direction = direction;
  req.params = params;
  req.param = params.front();
  req.verify = verify;
  req.refine = refine;
  req.value_max = value_max;
  req.threads = threads;
  dca::studies::check_request(req, db_path);
  json out;
  {
    py::gil_scoped_release nogil;
    dca::db::Store store(db_path);
    out = dca::studies::invert_lab_curve(store, req).result;
  }
  return out.dump();
}

}  // namespace

PYBIND11_MODULE(_dca, m) {
  m.doc() = "dca's compiled core; use the dca package, not this module";
  // Errors carry the messages the CLI prints (JSON path, allowed range).
  py::register_exception<dca::core::SceneError>(m, "SceneError", PyExc_ValueError);
  py::register_exception<dca::studies::SpecError>(m, "SpecError", PyExc_ValueError);
  py::register_exception<dca::calibration::LabCurveError>(m, "LabCurveError", PyExc_ValueError);
  py::register_exception<dca::db::DbError>(m, "StoreError", PyExc_RuntimeError);
  m.def("version_info", [] {
    py::dict d;
    d["version"] = dca::core::version();
    d["physics_version"] = dca::core::kPhysicsVersion;
    d["git_hash"] = dca::core::git_hash();
    d["build_type"] = dca::core::build_type();
    d["schema_version"] = dca::db::schema_migrations().size();
    d["python"] = DCA_BUILT_FOR_PYTHON;
    return d;
  });
  m.def("resolve_scene", &resolve_scene);
  m.def("run_scene", &run_scene);
  m.def("run_study", &run_study);
  m.def("fit_store", &fit_store);
  m.def("fit_power_law", &fit_power_law);
  m.def("invert", &invert);
  m.def("jiang_1979", &dca::calibration::jiang_1979);
  m.def("bracke_1989", &dca::calibration::bracke_1989);
  m.def("seebergh_berg_1992", &dca::calibration::seebergh_berg_1992);
  m.def("cox_voinov", &dca::calibration::cox_voinov);
}
