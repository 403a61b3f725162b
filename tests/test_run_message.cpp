// The message an MPI worker sends for an executed run (studies/run_message.hpp)
// must give back, through CBOR, exactly what was executed: the store on rank 0
// then equals a local one bit for bit (the MPI tests check that end to end,
// where mpirun can start; this checks it everywhere).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>

#include "studies/run_message.hpp"

using dca::studies::ExecutedRun;
using dca::studies::RunStatus;
using nlohmann::json;

namespace {

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

ExecutedRun through_cbor(std::size_t index, const ExecutedRun& e) {
  const json m = json::from_cbor(json::to_cbor(dca::studies::run_to_message(index, e)));
  CHECK(m.at("index").get<std::size_t>() == index);
  return dca::studies::run_from_message(m);
}

}  // namespace

TEST_CASE("Run message: record, samples and snapshot survive CBOR bit for bit", "[mpi][study]") {
  ExecutedRun e;
  e.outcome.status = RunStatus::ran;
  dca::db::RunRecord r;
  r.hash = "ab12";
  r.scene_name = "droplet";
  r.scene_json = R"({"name":"droplet"})";
  r.engine_version = "0.9";
  r.git_hash = "deadbeef";
  r.build_type = "Release";
  r.threads = 3;
  r.started = "2026-12-18T05:00:00Z";
  r.finished = "2026-12-18T05:00:01Z";
  r.wall_s = 1.0 / 3.0;
  r.t_end = 0.1 + 0.2;
  r.steps = 123456789012;
  r.particles = 4321;
  r.termination = "steady";
  r.detail = "steady after 0.3 s";
  r.summary_json = R"({"gamma":0.25})";
  r.warnings_json = R"(["thin wall"])";
  e.record = r;
  const double odd[] = {std::nan(""),
                        -0.0,
                        std::numeric_limits<double>::denorm_min(),
                        std::numeric_limits<double>::infinity(),
                        1e308,
                        0.1};
  for (int k = 0; k < 3; ++k) {
    dca::db::SampleRecord s;
    s.t = 0.01 * k + 1e-17;
    s.step = 10 * k;
    for (int i = 0; i < 6; ++i)
      s.values.emplace_back(std::string("q").append(std::to_string(i)), odd[(i + k) % 6]);
    e.samples.push_back(s);
  }
  dca::db::SnapshotRecord snap;
  snap.t = 0.3;
  snap.x = {1.5f, -0.0f, std::numeric_limits<float>::denorm_min()};
  snap.y = {2.5f, 3e-38f, 7.0f};
  snap.phase = {0, 1, 0};
  e.snapshot = snap;

  const ExecutedRun got = through_cbor(41, e);
  CHECK(got.outcome.status == RunStatus::ran);
  REQUIRE(got.record);
  const auto& g = *got.record;
  CHECK(g.hash == r.hash);
  CHECK(g.scene_name == r.scene_name);
  CHECK(g.scene_json == r.scene_json);
  CHECK(g.engine_version == r.engine_version);
  CHECK(g.git_hash == r.git_hash);
  CHECK(g.build_type == r.build_type);
  CHECK(g.threads == r.threads);
  CHECK(g.started == r.started);
  CHECK(g.finished == r.finished);
  CHECK(same_bits(g.wall_s, r.wall_s));
  CHECK(same_bits(g.t_end, r.t_end));
  CHECK(g.steps == r.steps);
  CHECK(g.particles == r.particles);
  CHECK(g.termination == r.termination);
  CHECK(g.detail == r.detail);
  CHECK(g.summary_json == r.summary_json);
  CHECK(g.warnings_json == r.warnings_json);
  // The outcome's result is read from the record, as for a reused run.
  CHECK(got.outcome.result.steps == r.steps);
  CHECK(got.outcome.result.summary.at("gamma") == 0.25);
  REQUIRE(got.samples.size() == e.samples.size());
  for (std::size_t k = 0; k < e.samples.size(); ++k) {
    CHECK(same_bits(got.samples[k].t, e.samples[k].t));
    CHECK(got.samples[k].step == e.samples[k].step);
    REQUIRE(got.samples[k].values.size() == e.samples[k].values.size());
    for (std::size_t i = 0; i < e.samples[k].values.size(); ++i) {
      CHECK(got.samples[k].values[i].first == e.samples[k].values[i].first);
      const double a = got.samples[k].values[i].second, b = e.samples[k].values[i].second;
      // NaN as NaN (its payload is not kept: the store writes every NaN as NULL).
      CHECK((std::isnan(b) ? std::isnan(a) : same_bits(a, b)));
    }
  }
  REQUIRE(got.snapshot);
  CHECK(same_bits(got.snapshot->t, snap.t));
  REQUIRE(got.snapshot->x.size() == 3);
  CHECK(std::memcmp(got.snapshot->x.data(), snap.x.data(), 3 * sizeof(float)) == 0);
  CHECK(std::memcmp(got.snapshot->y.data(), snap.y.data(), 3 * sizeof(float)) == 0);
  CHECK(got.snapshot->phase == snap.phase);
}

TEST_CASE("Run message: a failed run without a record keeps its error and wall time",
          "[mpi][study]") {
  ExecutedRun e;
  e.outcome.status = RunStatus::failed;
  e.outcome.error = "scene: out of memory";
  e.outcome.result.wall_s = 2.75;
  const ExecutedRun got = through_cbor(0, e);
  CHECK(got.outcome.status == RunStatus::failed);
  CHECK(got.outcome.error == e.outcome.error);
  CHECK(got.outcome.result.wall_s == 2.75);
  CHECK_FALSE(got.record);
  CHECK(got.samples.empty());
  CHECK_FALSE(got.snapshot);
}
