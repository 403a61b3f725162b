#include "core/scene_io/scene_json.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string_view>
#include <tuple>
#include <type_traits>

#include "core/errors.hpp"
#include "core/scene_io/json_fields.hpp"

namespace dca::core {
namespace {

using nlohmann::json;
using namespace json_fields;

// The law at index `index` of PairLaw, its parameters read from `own`.
template <std::size_t I = 1>
PairLaw parse_law(std::size_t index, const json& own, const std::string& path,
                  const std::vector<std::string>& extra) {
  if constexpr (I < std::variant_size_v<PairLaw>) {
    if (index == I) return parse_params<std::variant_alternative_t<I, PairLaw>>(own, path, extra);
    return parse_law<I + 1>(index, own, path, extra);
  } else {
    throw SceneError(path + "/law", "no law at index " + std::to_string(index));
  }
}

PairForce parse_pair_force(const json& j, const std::string& path) {
  require_object(j, path);
  const std::size_t law = j.contains("law") ? enum_at(j["law"], path + "/law", kPairLawOption)
                                            : kPairLawOption.default_value();
  std::vector<std::string> extra = {"law"};
  for (const auto& s : PairStrengthParams::kParams) extra.emplace_back(s.name);
  PairForce spec;
  json strengths = json::object(), own = json::object();
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it.key() == "law") continue;
    const bool is_strength =
        std::any_of(PairStrengthParams::kParams.begin(), PairStrengthParams::kParams.end(),
                    [&](const auto& s) { return s.name == it.key(); });
    (is_strength ? strengths : own)[it.key()] = it.value();
  }
  const auto st = parse_params<PairStrengthParams>(strengths, path);
  spec.strengths = {st.alpha1, st.alpha2};
  spec.law = parse_law(law, own, path, extra);
  return spec;
}

// /forces/<key> for model M: its parameter table, its enumerated options, and
// its own checks of what was given (parsed()).
template <class M>
M parse_model(const json& j, const std::string& path) {
  if constexpr (std::is_same_v<M, PairForce>) {
    return parse_pair_force(j, path);
  } else {
    std::vector<std::string> extra;
    if constexpr (requires { M::kOptions; })
      std::apply([&](const auto&... o) { (extra.emplace_back(o.name()), ...); }, M::kOptions);
    M m = parse_params<M>(j, path, extra);
    if constexpr (requires { M::kOptions; })
      std::apply(
          [&](const auto&... o) {
            (
                [&](const auto& opt) {
                  const std::string name(opt.name());
                  if (j.contains(name))
                    m.*(opt.field) = enum_at(j[name], path + "/" + name, *opt.option);
                }(o),
                ...);
          },
          M::kOptions);
    if constexpr (requires { m.parsed(path, [](std::string_view) { return true; }); })
      m.parsed(path, [&](std::string_view key) { return j.contains(std::string(key)); });
    return m;
  }
}

// "a, b or c" (conjunction "or"), or "a, b, c" (conjunction "").
std::string listed(const std::vector<std::string>& items, const std::string& conjunction) {
  std::string out;
  for (std::size_t k = 0; k < items.size(); ++k) {
    if (k > 0)
      out += (k + 1 == items.size() && !conjunction.empty()) ? " " + conjunction + " " : ", ";
    out += items[k];
  }
  return out;
}

// /forces: each model of the list under its key, at most one of an exclusive
// group (one bulk viscosity per scene).
void parse_forces(const json& f, Forces& forces) {
  std::vector<std::string> keys;
  ForceModels::for_each([&]<class E>() { keys.emplace_back(E::Model::kKey); });
  check_keys(f, "/forces", keys);
  std::vector<std::pair<std::string_view, std::string_view>> groups;  // group, key
  ForceModels::for_each([&]<class E>() {
    using M = typename E::Model;
    auto& field = forces.*E::field;
    const std::string key(M::kKey), path = "/forces/" + key;
    field.reset();
    if (!f.contains(key)) return;
    field = parse_model<M>(f[key], path);
    if constexpr (requires { field->check(path); }) field->check(path);
    if constexpr (requires { M::kExclusive; }) {
      for (const auto& [group, other] : groups)
        if (group == M::kExclusive)
          throw SceneError(path, "one " + std::string(group) + " per scene: remove " +
                                     std::string(other) + " or this");
      groups.emplace_back(M::kExclusive, M::kKey);
    }
  });
  // Pinning holds the lines that the friction finds and follows.
  if (forces.contact_line_pinning && !forces.contact_line_friction)
    throw SceneError("/forces/contact_line_pinning",
                     "needs /forces/contact_line_friction too: its region and speed window find "
                     "and follow the contact lines (zeta may be 0)");
}

// What a model may resolve once the scene is read (Eq. 18 needs eta and L0).
void resolve_forces(Scene& s) {
  ForceContext ctx;
  ctx.L0 = s.resolution.L0;
  ctx.eta = s.material.eta;
  ForceModels::for_each([&]<class E>() {
    auto& field = s.forces.*E::field;
    if constexpr (requires { field->resolve(ctx); })
      if (field) field->resolve(ctx);
  });
}

// One block: its lattice by cells, or by size (m, a whole number of L0 per axis).
Block parse_block(const json& b, const std::string& p, const Scene& s) {
  check_keys(b, p, {"phase", "origin", "cells", "size", "velocity", "start_time"});
  Block blk;
  if (b.contains("phase")) blk.phase = enum_at(b["phase"], p + "/phase", kPhaseOption);
  if (!b.contains("cells") && !b.contains("size"))
    throw SceneError(p + "/cells", "required: particles per axis (or size, m per axis)");
  if (b.contains("cells") && b.contains("size"))
    throw SceneError(p + "/size", "give cells (particles per axis) or size (m per axis), not both");
  std::array<double, 2> cells{};
  const double L0 = s.resolution.L0;
  if (b.contains("cells")) {
    cells = array_at<std::array<double, 2>>(b["cells"], p + "/cells", 2, true, 1, 1e5);
  } else {
    const auto size = array_at<std::array<double, 2>>(b["size"], p + "/size", 2, false, 0, 1e3);
    for (int d = 0; d < 2; ++d) {
      const double n = size[d] / L0, whole = std::round(n);
      if (!(whole >= 1) || std::abs(n - whole) > 1e-6 * whole) {
        char buf[240];
        std::snprintf(buf, sizeof buf,
                      "%.6g m is %.6g L0 at L0 = %.6g m: a size must be a whole number (>= 1) "
                      "of L0 (nearest: %.6g m)",
                      size[d], n, L0, std::max(whole, 1.0) * L0);
        throw SceneError(p + "/size/" + std::to_string(d), buf);
      }
      cells[d] = whole;
    }
    blk.size = size;
  }
  if (cells[0] * cells[1] > 5e7)
    throw SceneError(p + (blk.size ? "/size" : "/cells"), "more than 5e7 particles in one block");
  blk.cells = {static_cast<int>(cells[0]), static_cast<int>(cells[1]), 1};
  if (b.contains("origin")) {
    const auto o = array_at<std::array<double, 2>>(b["origin"], p + "/origin", 2, false, -1e3, 1e3);
    blk.origin = {o[0], o[1], 0};
  }
  if (b.contains("velocity")) {
    const auto v =
        array_at<std::array<double, 2>>(b["velocity"], p + "/velocity", 2, false, -1e3, 1e3);
    blk.velocity = {v[0], v[1], 0};
  }
  if (b.contains("start_time")) {
    blk.start_time = number_at(b["start_time"], p + "/start_time");
    if (blk.start_time < 0 || blk.start_time > 1e3)
      throw SceneError(p + "/start_time", "allowed [0, 1000] s");
  }
  if (s.periodic_x) {
    // A block lies within one period: its lattice is not wrapped.
    const double lo = blk.origin[0], hi = lo + blk.cells[0] * L0, tol = 1e-9 * L0;
    if (lo < (*s.periodic_x)[0] - tol || hi > (*s.periodic_x)[1] + tol) {
      char buf[240];
      std::snprintf(buf, sizeof buf,
                    "the block spans x in [%.6g, %.6g] m, across the period [%.6g, %.6g] m "
                    "(/geometry/periodic_x): a block must lie within it",
                    lo, hi, (*s.periodic_x)[0], (*s.periodic_x)[1]);
      throw SceneError(p, buf);
    }
  }
  return blk;
}

// /geometry: the particle blocks (by cells, or by size in metres so that a
// scene keeps its physical size at another L0), the optional periodic x axis,
// the initial jitter and the escape margin.
// Two blocks that share space would put particles on top of one another (the
// run then blows up): refused, naming both. Blocks that only touch are fine.
void refuse_overlaps(const Scene& s) {
  const double L0 = s.resolution.L0;
  for (std::size_t a = 0; a < s.blocks.size(); ++a)
    for (std::size_t b = 0; b < a; ++b) {
      const Block &A = s.blocks[a], &B = s.blocks[b];
      bool overlap = true;
      for (int d = 0; d < s.dimension && overlap; ++d) {
        const double lo = std::max(A.origin[d], B.origin[d]);
        const double hi = std::min(A.origin[d] + A.cells[d] * L0, B.origin[d] + B.cells[d] * L0);
        overlap = hi - lo > 0.5 * L0;
      }
      if (overlap)
        throw SceneError("/geometry/blocks/" + std::to_string(a),
                         "overlaps block " + std::to_string(b) +
                             ": blocks may touch but not share space (their particles would "
                             "coincide)");
    }
}

void parse_geometry(const json& g, Scene& s) {
  check_keys(g, "/geometry", {"blocks", "domain_margin", "jitter", "seed", "periodic_x"});
  if (g.contains("jitter")) {
    s.jitter = number_at(g["jitter"], "/geometry/jitter");
    if (!(s.jitter >= 0) || s.jitter > 0.25)
      throw SceneError("/geometry/jitter",
                       "allowed [0, 0.25] L0 (initial displacement of liquid particles)");
  }
  if (g.contains("seed")) {
    const double sd = number_at(g["seed"], "/geometry/seed");
    if (std::floor(sd) != sd || sd < 0 || sd > 2147483647)
      throw SceneError("/geometry/seed", "allowed an integer in [0, 2147483647]");
    s.seed = static_cast<int>(sd);
  }
  if (g.contains("domain_margin")) {
    s.domain_margin = number_at(g["domain_margin"], "/geometry/domain_margin");
    if (!(s.domain_margin > 0) || s.domain_margin > 1e3)
      throw SceneError("/geometry/domain_margin", "allowed (0, 1000] extents");
  }
  if (g.contains("periodic_x")) {
    const auto x = array_at<std::array<double, 2>>(g["periodic_x"], "/geometry/periodic_x", 2,
                                                   false, -1e3, 1e3);
    if (!(x[1] > x[0]))
      throw SceneError("/geometry/periodic_x", "[x_lo, x_hi] in m with x_hi > x_lo");
    s.periodic_x = x;
  }
  if (!g.contains("blocks") || !g["blocks"].is_array() || g["blocks"].empty())
    throw SceneError("/geometry/blocks", "required: a non-empty array of blocks");
  for (std::size_t k = 0; k < g["blocks"].size(); ++k)
    s.blocks.push_back(parse_block(g["blocks"][k], "/geometry/blocks/" + std::to_string(k), s));
  refuse_overlaps(s);
}

}  // namespace

Scene parse_scene(const json& j) {
  check_json_depth(j, "the scene");
  check_keys(j, "",
             {"name", "description", "dimension", "material", "resolution", "kernel", "density",
              "forces", "geometry", "time", "probes", "stop", "output", "threads", "substrate",
              "numerics", "stability"});
  Scene s;
  if (j.contains("name")) s.name = string_at(j["name"], "/name");
  if (s.name.empty() || s.name.find_first_of("/\\") != std::string::npos)
    throw SceneError("/name", "must be a non-empty name without path separators");
  if (j.contains("description")) string_at(j["description"], "/description");
  if (j.contains("dimension")) {
    const double d = number_at(j["dimension"], "/dimension");
    if (d != 2) throw SceneError("/dimension", "only dimension 2 is built; allowed [2, 2]");
  }
  if (j.contains("threads")) {
    const double t = number_at(j["threads"], "/threads");
    if (t < 0 || t > 1024 || std::floor(t) != t)
      throw SceneError("/threads", "allowed [0, 1024] (integer; 0 = default)");
    s.threads = static_cast<unsigned>(t);
  }
  if (j.contains("material")) s.material = parse_params<Material>(j["material"], "/material");
  if (j.contains("resolution"))
    s.resolution = parse_params<Resolution>(j["resolution"], "/resolution");
  if (j.contains("kernel")) {
    s.kernel = parse_params<KernelSpec>(j["kernel"], "/kernel", {"type", "cutoff"});
    if (j["kernel"].contains("type"))
      s.kernel.type = enum_at(j["kernel"]["type"], "/kernel/type", kKernelTypeOption);
    if (j["kernel"].contains("cutoff"))
      s.kernel.cutoff = enum_at(j["kernel"]["cutoff"], "/kernel/cutoff", kKernelCutoffOption);
  }
  if (j.contains("numerics")) {
    s.numerics = parse_params<NumericsSpec>(j["numerics"], "/numerics", {"pair_precision"});
    if (j["numerics"].contains("pair_precision"))
      s.numerics.pair_precision =
          enum_at(j["numerics"]["pair_precision"], "/numerics/pair_precision", kPrecisionOption);
  }
  if (j.contains("stability"))
    s.stability = parse_params<StabilitySpec>(j["stability"], "/stability");
  if (j.contains("density")) s.density = enum_at(j["density"], "/density", kDensityOption);
  if (!j.contains("forces"))
    throw SceneError("/forces", "required: the forces the scene uses, by name");
  parse_forces(j["forces"], s.forces);
  if (!j.contains("geometry"))
    throw SceneError("/geometry", "required: at least one particle block");
  parse_geometry(j["geometry"], s);
  if (j.contains("time")) s.time = parse_params<TimeSpec>(j["time"], "/time");
  if (j.contains("probes")) {
    const json& pj = j["probes"];
    std::vector<std::string> keys;
    for_each_probe([&](auto tag) { keys.emplace_back(decltype(tag)::type::kKey); });
    check_keys(pj, "/probes", keys);
    for_each_probe([&](auto tag) {
      using Spec = typename decltype(tag)::type;
      const std::string key(Spec::kKey);
      if (pj.contains(key)) s.probe_spec = parse_params<Spec>(pj[key], "/probes/" + key);
    });
    if (pj.size() > 1) throw SceneError("/probes", "a scene has one probe: " + listed(keys, "or"));
  }
  if (j.contains("stop")) {
    check_keys(j["stop"], "/stop", {"steady"});
    if (j["stop"].contains("steady"))
      s.steady = parse_params<SteadySpec>(j["stop"]["steady"], "/stop/steady");
    // Probes with their own stop rule declare no steady signal.
    std::vector<std::string> watched;
    bool watches = false;
    for_each_probe([&](auto tag) {
      using Spec = typename decltype(tag)::type;
      if (Spec::kSteadySignal.empty()) return;
      watched.push_back("/probes/" + std::string(Spec::kKey) + ": " +
                        std::string(Spec::kSteadySignal));
      watches = watches || s.probe<Spec>();
    });
    if (s.steady && !watches)
      throw SceneError("/stop/steady", "needs a probe to watch (" + listed(watched, "") + ")");
  }
  if (j.contains("substrate")) {
    const json& sj = j["substrate"];
    SubstrateSpec sub = parse_params<SubstrateSpec>(sj, "/substrate", {"direction"});
    if (sj.contains("direction"))
      sub.direction = enum_at(sj["direction"], "/substrate/direction", kDirectionOption);
    const auto k = static_cast<std::size_t>(sub.block);
    if (k >= s.blocks.size() || s.blocks[k].phase != Phase::solid)
      throw SceneError("/substrate/block", "must index a solid block of /geometry/blocks (0.." +
                                               std::to_string(s.blocks.size() - 1) + ")");
    const auto& bv = s.blocks[k].velocity;
    if (bv[0] != 0 || bv[1] != 0 || s.blocks[k].start_time != 0)
      throw SceneError("/geometry/blocks/" + std::to_string(k),
                       "the substrate block's velocity and start_time are set by /substrate");
    s.substrate = sub;
  }
  resolve_forces(s);
  if (j.contains("output")) {
    check_keys(j["output"], "/output", {"vtk"});
    if (j["output"].contains("vtk")) {
      s.vtk = parse_params<VtkSpec>(j["output"]["vtk"], "/output/vtk", {"dir"});
      if (j["output"]["vtk"].contains("dir"))
        s.vtk.dir = string_at(j["output"]["vtk"]["dir"], "/output/vtk/dir");
    }
  }
  return s;
}

void check_json_depth(const json& j, const std::string& what) {
  // Iterative: the check must not recurse as deep as the document.
  std::vector<std::pair<const json*, int>> todo{{&j, 1}};
  while (!todo.empty()) {
    const auto [v, d] = todo.back();
    todo.pop_back();
    if (!v->is_structured()) continue;
    if (d > kMaxJsonDepth)
      throw SceneError("", what + " is nested deeper than " + std::to_string(kMaxJsonDepth) +
                               " levels; allowed at most " + std::to_string(kMaxJsonDepth));
    for (const auto& c : *v) todo.emplace_back(&c, d + 1);
  }
}

json read_json_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw SceneError("", "cannot open '" + path + "'");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string text = ss.str();
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw SceneError("", "'" + path + "' is empty");
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw SceneError("", "'" + path + "' is not valid JSON: " + e.what());
  }
  check_json_depth(j, "'" + path + "'");
  return j;
}

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  json j = read_json_file(path);
  if (!j.is_object()) throw SceneError("/", "a scene file must hold a JSON object");
  for (const auto& o : overrides) apply_override(j, o);
  return parse_scene(j);
}

}  // namespace dca::core
