#include "studies/run_message.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

namespace dca::studies {

using nlohmann::json;

namespace {

json binary_of(const void* p, std::size_t bytes) {
  std::vector<std::uint8_t> v(bytes);
  if (bytes) std::memcpy(v.data(), p, bytes);
  return json::binary(std::move(v));
}

template <class T>
std::vector<T> from_binary(const json& j) {
  const auto& b = j.get_binary();
  std::vector<T> v(b.size() / sizeof(T));
  if (!v.empty()) std::memcpy(v.data(), b.data(), v.size() * sizeof(T));
  return v;
}

}  // namespace

json run_to_message(std::size_t index, const ExecutedRun& e) {
  const RunOutcome& o = e.outcome;
  json j = {{"index", index},
            {"status", to_string(o.status)},
            {"error", o.error},
            {"wall_s", o.result.wall_s}};
  if (e.record) {
    const db::RunRecord& r = *e.record;
    j["record"] = {{"hash", r.hash},
                   {"scene_name", r.scene_name},
                   {"scene_json", r.scene_json},
                   {"engine_version", r.engine_version},
                   {"physics_version", r.physics_version},
                   {"git_hash", r.git_hash},
                   {"build_type", r.build_type},
                   {"threads", r.threads},
                   {"started", r.started},
                   {"finished", r.finished},
                   {"wall_s", r.wall_s},
                   {"t_end", r.t_end},
                   {"steps", r.steps},
                   {"particles", r.particles},
                   {"termination", r.termination},
                   {"detail", r.detail},
                   {"summary_json", r.summary_json},
                   {"warnings_json", r.warnings_json}};
  }
  json samples = json::array();
  for (const auto& s : e.samples) {
    json keys = json::array(), values = json::array();
    for (const auto& [k, v] : s.values) keys.push_back(k), values.push_back(v);
    samples.push_back({{"t", s.t}, {"step", s.step}, {"keys", keys}, {"values", values}});
  }
  j["samples"] = std::move(samples);
  if (e.snapshot) {
    const auto& s = *e.snapshot;
    j["snapshot"] = {{"t", s.t},
                     {"x", binary_of(s.x.data(), s.x.size() * sizeof(float))},
                     {"y", binary_of(s.y.data(), s.y.size() * sizeof(float))},
                     {"phase", binary_of(s.phase.data(), s.phase.size())}};
  }
  return j;
}

ExecutedRun run_from_message(const json& j) {
  ExecutedRun e;
  RunOutcome& o = e.outcome;
  o.status = j.at("status").get<std::string>() == "ran" ? RunStatus::ran : RunStatus::failed;
  o.error = j.at("error").get<std::string>();
  if (j.contains("record")) {
    const json& r = j["record"];
    db::RunRecord rec;
    rec.hash = r.at("hash");
    rec.scene_name = r.at("scene_name");
    rec.scene_json = r.at("scene_json");
    rec.engine_version = r.at("engine_version");
    rec.physics_version = r.at("physics_version");
    rec.git_hash = r.at("git_hash");
    rec.build_type = r.at("build_type");
    rec.threads = r.at("threads");
    rec.started = r.at("started");
    rec.finished = r.at("finished");
    rec.wall_s = r.at("wall_s");
    rec.t_end = r.at("t_end");
    rec.steps = r.at("steps");
    rec.particles = r.at("particles");
    rec.termination = r.at("termination");
    rec.detail = r.at("detail");
    rec.summary_json = r.at("summary_json");
    rec.warnings_json = r.at("warnings_json");
    o.result = result_from_record(rec);
    e.record = std::move(rec);
  } else {
    o.result.wall_s = j.at("wall_s").get<double>();
  }
  for (const auto& s : j.at("samples")) {
    db::SampleRecord r;
    r.t = s.at("t");
    r.step = s.at("step");
    const auto& k = s.at("keys");
    const auto& v = s.at("values");
    for (std::size_t i = 0; i < k.size() && i < v.size(); ++i)
      r.values.emplace_back(k[i].get<std::string>(),
                            v[i].is_number() ? v[i].get<double>() : std::nan(""));
    e.samples.push_back(std::move(r));
  }
  if (j.contains("snapshot")) {
    const json& s = j["snapshot"];
    db::SnapshotRecord snap;
    snap.t = s.at("t");
    snap.x = from_binary<float>(s.at("x"));
    snap.y = from_binary<float>(s.at("y"));
    snap.phase = from_binary<std::uint8_t>(s.at("phase"));
    e.snapshot = std::move(snap);
  }
  return e;
}

}  // namespace dca::studies
