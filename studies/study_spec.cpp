#include "studies/study_spec.hpp"

#include <cmath>
#include <filesystem>

#include "core/errors.hpp"
#include "core/scene_io/aliases.hpp"
#include "core/scene_io/json_fields.hpp"
#include "core/scene_io/scene_json.hpp"

using nlohmann::json;
namespace fs = std::filesystem;

namespace dca::studies {
namespace {

namespace jf = core::json_fields;

// Runs f; a SceneError from the json_fields helpers becomes a SpecError with the label.
template <class F>
auto with_label(const std::string& label, F&& f) {
  try {
    return f();
  } catch (const core::SceneError& e) {
    throw SpecError(label + ": " + e.what());
  }
}

std::string param_at(const json& v, const std::string& path) {
  const std::string p = jf::string_at(v, path);
  if (p.empty() || p.front() == '.' || p.back() == '.')
    throw core::SceneError(path, "expected a dotted scene path such as 'substrate.speed'");
  return expand_param(p);
}

std::vector<json> range_values(const json& r, const std::string& path) {
  jf::check_keys(r, path, {"from", "to", "count", "spacing"});
  for (const char* k : {"from", "to", "count"})
    if (!r.contains(k)) throw core::SceneError(path + "/" + k, "required");
  const double from = jf::number_at(r["from"], path + "/from");
  const double to = jf::number_at(r["to"], path + "/to");
  const double count = jf::number_at(r["count"], path + "/count");
  if (std::floor(count) != count || count < 1 || count > 10000)
    throw core::SceneError(path + "/count", "allowed an integer in [1, 10000]");
  std::string spacing = "linear";
  if (r.contains("spacing")) spacing = jf::string_at(r["spacing"], path + "/spacing");
  if (spacing != "linear" && spacing != "log")
    throw core::SceneError(path + "/spacing",
                           "unknown spacing '" + spacing + "'; allowed linear, log");
  if (spacing == "log" && !(from > 0 && to > 0))
    throw core::SceneError(path, "log spacing needs from > 0 and to > 0");
  const int n = static_cast<int>(count);
  if (n == 1 && from != to)
    throw core::SceneError(path + "/count", "a range with from != to needs count >= 2");
  std::vector<json> v;
  for (int k = 0; k < n; ++k) {
    const double f = n == 1 ? 0.0 : static_cast<double>(k) / (n - 1);
    double x = spacing == "log" ? from * std::pow(to / from, f) : from + f * (to - from);
    if (k == n - 1) x = to;  // the end point exactly as written
    v.emplace_back(x);
  }
  return v;
}

VaryAxis parse_axis(const json& a, const std::string& path) {
  jf::check_keys(a, path, {"param", "values", "range", "times"});
  if (!a.contains("param"))
    throw core::SceneError(path + "/param", "required: the scene parameter");
  VaryAxis ax;
  ax.param = param_at(a["param"], path + "/param");
  if (!a.contains("values") && !a.contains("range"))
    throw core::SceneError(path, "give 'values' (a list), 'range', or both (range first)");
  if (a.contains("range")) ax.values = range_values(a["range"], path + "/range");
  if (a.contains("values")) {
    const json& v = a["values"];
    if (!v.is_array() || v.empty())
      throw core::SceneError(path + "/values", "expected a non-empty list");
    for (std::size_t k = 0; k < v.size(); ++k) {
      const std::string p = path + "/values/" + std::to_string(k);
      if (v[k].is_number())
        jf::number_at(v[k], p);
      else if (!v[k].is_string())
        throw core::SceneError(
            p, std::string("expected a number or a string, got ") + v[k].type_name());
      ax.values.push_back(v[k]);
    }
  }
  if (a.contains("times")) {
    ax.times = param_at(a["times"], path + "/times");
    for (std::size_t k = 0; k < ax.values.size(); ++k)
      if (!ax.values[k].is_number())
        throw core::SceneError(path + "/values/" + std::to_string(k),
                               "'times' multiplies numbers only");
  }
  return ax;
}

StudyType type_at(const json& v, const std::string& path) {
  const std::string t = jf::string_at(v, path);
  if (t == "sweep") return StudyType::sweep;
  if (t == "surface_tension") return StudyType::surface_tension;
  if (t == "contact_angle") return StudyType::contact_angle;
  throw core::SceneError(path,
                         "unknown type '" + t + "'; allowed sweep, surface_tension, contact_angle");
}

}  // namespace

const char* to_string(StudyType t) {
  switch (t) {
    case StudyType::sweep:
      return "sweep";
    case StudyType::surface_tension:
      return "surface_tension";
    case StudyType::contact_angle:
      return "contact_angle";
  }
  return "sweep";
}

std::string expand_param(const std::string& name) {
  return core::expand_alias(name);
}

StudySpec parse_study_spec(const json& j, const std::string& base_dir, const std::string& label) {
  return with_label(label, [&] {
    core::check_json_depth(j, "the spec");
    jf::check_keys(j, "",
                   {"name", "description", "cost", "type", "scene", "set", "vary", "linked",
                    "probes", "stop", "time", "repeats", "use_calibrations", "target"});
    StudySpec s;
    s.source = j;
    if (!j.contains("name")) throw core::SceneError("/name", "required: the study's name");
    s.name = jf::string_at(j["name"], "/name");
    if (s.name.empty()) throw core::SceneError("/name", "must not be empty");
    if (j.contains("description")) s.description = jf::string_at(j["description"], "/description");
    if (j.contains("cost")) s.cost = jf::string_at(j["cost"], "/cost");
    if (j.contains("type")) s.type = type_at(j["type"], "/type");
    if (!j.contains("scene")) throw core::SceneError("/scene", "required: a scene JSON file");
    {
      fs::path p = jf::string_at(j["scene"], "/scene");
      if (p.is_relative() && !base_dir.empty()) p = fs::path(base_dir) / p;
      s.scene_path = p.lexically_normal().string();
      try {
        s.scene_json = core::read_json_file(s.scene_path);
      } catch (const std::exception& e) {
        throw core::SceneError("/scene", e.what());
      }
    }
    if (j.contains("set")) {
      jf::require_object(j["set"], "/set");
      for (auto it = j["set"].begin(); it != j["set"].end(); ++it) {
        const std::string p = "/set/" + it.key();
        param_at(json(it.key()), p);
        if (it->is_null() || it->is_object())
          throw core::SceneError(p, "expected a number, string, boolean or list");
        if (it->is_number()) jf::number_at(*it, p);
        s.set[expand_param(it.key())] = *it;
      }
    }
    for (const char* k : {"probes", "stop", "time"})
      if (j.contains(k)) jf::require_object(j[k], std::string("/") + k);
    if (j.contains("probes")) s.probes = j["probes"];
    if (j.contains("stop")) s.stop = j["stop"];
    if (j.contains("time")) s.time = j["time"];
    if (j.contains("vary")) {
      const json& v = j["vary"];
      if (!v.is_array()) throw core::SceneError("/vary", "expected a list of axes");
      for (std::size_t k = 0; k < v.size(); ++k) {
        s.vary.push_back(parse_axis(v[k], "/vary/" + std::to_string(k)));
        for (std::size_t m = 0; m + 1 < s.vary.size(); ++m)
          if (s.vary[m].param == s.vary.back().param)
            throw core::SceneError(
                "/vary/" + std::to_string(k) + "/param",
                "'" + s.vary.back().param + "' is already varied by /vary/" + std::to_string(m));
      }
    }
    if (j.contains("linked")) {
      const json& l = j["linked"];
      if (!l.is_array()) throw core::SceneError("/linked", "expected a list");
      for (std::size_t k = 0; k < l.size(); ++k) {
        const std::string p = "/linked/" + std::to_string(k);
        jf::check_keys(l[k], p, {"param", "from", "factor"});
        for (const char* key : {"param", "from", "factor"})
          if (!l[k].contains(key)) throw core::SceneError(p + "/" + key, "required");
        LinkedParam lp;
        lp.param = param_at(l[k]["param"], p + "/param");
        lp.from = param_at(l[k]["from"], p + "/from");
        lp.factor = jf::number_at(l[k]["factor"], p + "/factor");
        if (lp.param == lp.from) throw core::SceneError(p, "a parameter cannot follow itself");
        for (const auto& ax : s.vary)
          if (ax.param == lp.param)
            throw core::SceneError(p + "/param", "'" + lp.param + "' is also varied in /vary");
        s.linked.push_back(lp);
      }
    }
    if (j.contains("repeats")) {
      const double r = jf::number_at(j["repeats"], "/repeats");
      if (std::floor(r) != r || r < 1 || r > 1000)
        throw core::SceneError("/repeats", "allowed an integer in [1, 1000]");
      s.repeats = static_cast<int>(r);
    }
    if (j.contains("use_calibrations")) {
      const json& u = j["use_calibrations"];
      if (!u.is_array()) throw core::SceneError("/use_calibrations", "expected a list");
      for (std::size_t k = 0; k < u.size(); ++k) {
        const std::string p = "/use_calibrations/" + std::to_string(k);
        const std::string name = jf::string_at(u[k], p);
        if (name != "alpha1" && name != "alpha2" && name != "alpha2@sessile" &&
            name != "alpha2@tube" && name != "gamma")
          throw core::SceneError(p, "unknown calibrated value '" + name +
                                        "'; allowed alpha1, alpha2 (the latest contact-angle "
                                        "calibration), alpha2@sessile, alpha2@tube, gamma");
        s.use_calibrations.push_back(name);
      }
    }
    if (j.contains("target")) {
      const double t = jf::number_at(j["target"], "/target");
      if (s.type == StudyType::sweep)
        throw core::SceneError("/target",
                               "only a surface_tension or contact_angle study has a target");
      if (s.type == StudyType::surface_tension && !(t > 0 && t < 10))
        throw core::SceneError("/target", "allowed (0, 10) N/m (the target surface tension)");
      if (s.type == StudyType::contact_angle && !(t > 0 && t < 180))
        throw core::SceneError("/target", "allowed (0, 180) degrees (the target static angle)");
      s.target = t;
    }
    if (s.type != StudyType::sweep) {
      const std::string want = s.type == StudyType::surface_tension ? "forces.pair_force.alpha1"
                                                                    : "forces.pair_force.alpha2";
      if (s.vary.size() != 1 || s.vary[0].param != want)
        throw core::SceneError("/vary", std::string("a ") + to_string(s.type) +
                                            " study varies exactly one parameter: " + want);
    }
    return s;
  });
}

StudySpec load_study_spec(const std::string& path) {
  json j;
  try {
    j = core::read_json_file(path);
  } catch (const std::exception& e) {
    throw SpecError(std::string("study spec: ") + e.what());
  }
  return parse_study_spec(j, fs::path(path).parent_path().string(), "study spec '" + path + "'");
}

}  // namespace dca::studies
