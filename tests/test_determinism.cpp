// Determinism (issue 9, part 7): a scene gives bit-identical samples and
// particles for the same thread count, and (dca's loops have no
// schedule-dependent reductions) for 1, 2 and 3 threads too. What can change
// the bits: the machine's vector width under -march=native (the SIMD
// reduction inside one particle's neighbour sum is ordered by lane) and the
// compiler; README "Reliability" says so.
#include <catch2/catch.hpp>

#include <cstring>
#include <vector>

#include "core/scene_io/scene_json.hpp"
#include "core/simulation.hpp"

namespace {

// Every sample value and every particle's position and velocity, in id order,
// as raw bits.
std::vector<double> fingerprint(const std::string& scene, std::vector<std::string> sets,
                                unsigned threads) {
  sets.push_back("threads=" + std::to_string(threads));
  dca::core::Simulation<2> sim(dca::core::load_scene(DCA_SOURCE_DIR "/scenes/" + scene, sets));
  const auto r = sim.run();
  std::vector<double> out;
  for (const auto& s : r.samples) {
    out.push_back(s.t);
    for (const auto& [k, v] : s.values) out.push_back(v);
  }
  const auto& p = sim.particles();
  std::vector<double> state(4 * p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    for (int d = 0; d < 2; ++d) {
      state[4 * p.id[i] + d] = p.x[i][d];
      state[4 * p.id[i] + 2 + d] = p.v[i][d];
    }
  out.insert(out.end(), state.begin(), state.end());
  return out;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

}  // namespace

TEST_CASE("Determinism: the tube's samples and particles are bit-identical for 1, 2 and 3 threads",
          "[determinism]") {
  // Walls, the interfacial viscosity, the pair force, gravity and a moving
  // substrate: 100 steps with the substrate already moving.
  auto sets = [](const char* precision) {
    return std::vector<std::string>{"time.max_steps=100", "substrate.settle=0",
                                    "substrate.ramp=0.0001", "probes.tube.every=20",
                                    "numerics.pair_precision=" + std::string(precision)};
  };
  const auto a = fingerprint("capillary_tube.json", sets("double"), 1);
  REQUIRE(a.size() > 4 * 7000);
  CHECK(same_bits(a, fingerprint("capillary_tube.json", sets("double"), 1)));
  CHECK(same_bits(a, fingerprint("capillary_tube.json", sets("double"), 2)));
  CHECK(same_bits(a, fingerprint("capillary_tube.json", sets("double"), 3)));
  const auto f = fingerprint("capillary_tube.json", sets("float"), 1);
  CHECK_FALSE(same_bits(a, f));  // the float loops are another computation
  CHECK(same_bits(f, fingerprint("capillary_tube.json", sets("float"), 2)));
}

TEST_CASE("Determinism: a sessile drop's samples are bit-identical for 1 and 2 threads",
          "[determinism]") {
  const std::vector<std::string> sets = {"time.max_steps=300"};
  const auto a = fingerprint("sessile_droplet_quick.json", sets, 1);
  CHECK(same_bits(a, fingerprint("sessile_droplet_quick.json", sets, 1)));
  CHECK(same_bits(a, fingerprint("sessile_droplet_quick.json", sets, 2)));
}

TEST_CASE("Determinism: contact-line friction is bit-identical for 1 and 2 threads",
          "[determinism][contact_line]") {
  // Moving from the first step, so that the lines have a speed and the friction
  // acts within the 300 steps (speed_window cut to 0.2 ms).
  const std::vector<std::string> sets = {"time.max_steps=300",
                                         "substrate.settle=0",
                                         "substrate.ramp=0",
                                         "speed=0.13",
                                         "forces.contact_line_friction.zeta=1.2",
                                         "forces.contact_line_friction.speed_window=2e-4"};
  const auto a = fingerprint("capillary_tube_friction.json", sets, 1);
  CHECK(same_bits(a, fingerprint("capillary_tube_friction.json", sets, 1)));
  CHECK(same_bits(a, fingerprint("capillary_tube_friction.json", sets, 2)));
  auto off = sets;
  off.back() = "forces.contact_line_friction.zeta=0";  // and it did act
  off.push_back("forces.contact_line_friction.speed_window=2e-4");
  CHECK_FALSE(same_bits(a, fingerprint("capillary_tube_friction.json", off, 1)));
}
