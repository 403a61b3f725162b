// One SPH simulation of a Scene: weakly compressible SPH with summation density
// (Bao et al., arXiv:1804.02770, Eqs. 5-14, 20), kick-drift-kick time stepping.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "core/cell_list.hpp"
#include "core/contact_lines.hpp"
#include "core/forces/force_models.hpp"
#include "core/forces/tait_eos.hpp"
#include "core/kernels.hpp"
#include "core/packed_particles.hpp"
#include "core/pair_loops.hpp"
#include "core/particles.hpp"
#include "core/probes/droplet_probe.hpp"
#include "core/probes/sessile_probe.hpp"
#include "core/probes/slip_probe.hpp"
#include "core/probes/tube_probe.hpp"
#include "core/run_result.hpp"
#include "core/scene.hpp"
#include "core/wall_frame.hpp"

namespace dca::core {

struct TimeStepLimits {
  double sound, force, viscous;
  double min() const { return std::min(sound, std::min(force, viscous)); }
};

// Wall seconds spent in each phase of the steps so far (refresh() included).
struct PhaseTimes {
  double neighbours = 0, density = 0, forces = 0, integration = 0, probes = 0;
  double contact_lines = 0;  // finding and following them, and their forces (after the pair loop)
  double total() const {
    return neighbours + density + forces + integration + probes + contact_lines;
  }
};

template <int Dim>
class Simulation {
 public:
  using V = Vec<Dim>;
  // Builds the particles and evaluates the initial forces. Throws SceneError for
  // a scene that cannot run (no particles, fixed dt above the CFL limit, ...).
  explicit Simulation(const Scene& scene);

  // Steps until the stop rule, the time limit or an instability.
  RunResult run(const ProgressFn& progress = {});
  // One kick-drift-kick step; returns false (and sets failure()) on instability.
  bool step();

  Termination failure() const { return fail_reason_; }
  const std::string& failure_detail() const { return fail_detail_; }
  double time() const { return t_; }
  long steps() const { return steps_; }
  double dt() const { return dt_; }
  TimeStepLimits dt_limits() const;
  // The sound limit cfl_sound h / (c + v) at a speed v, with the run's c (the
  // mass-scaled one): dt_limits' at v = V_max, the cost model's at the wall's.
  double sound_dt(double v) const;
  const Particles<Dim>& particles() const { return p_; }
  // Each solid's wall normal and depth, where a wall model needs them (else empty).
  const WallFrames<Dim>& wall_frames() const { return wall_frames_; }
  Particles<Dim>& particles() { return p_; }
  const Scene& scene() const { return scene_; }
  const std::vector<std::string>& warnings() const { return warnings_; }
  // The run's extremes so far: largest V/c and (rho - rho0)/rho0 of a liquid
  // particle, smallest dt; what the stability guards watch.
  struct Diagnostics {
    double max_mach, max_compression, min_dt, max_dt;
  };
  Diagnostics diagnostics() const { return {max_mach_, max_compression_, dt_min_, dt_max_}; }
  // Mean number of other particles within the kernel cut-off (self excluded).
  double neighbours_mean();
  const PhaseTimes& phase_times() const { return times_; }
  PhaseTimes& phase_times() { return times_; }  // run() adds its probe time
  // Bytes held by the particle data, the cell list and the packed loop copies.
  std::size_t bytes() const;

  // Recomputes density, pressure and accelerations for the current positions
  // (after a caller edited particles, e.g. in tests).
  void refresh();
  DropletMeasurement measure_droplet();
  SessileMeasurement measure_sessile();
  SlipMeasurement measure_slip();
  // The slip channel's walls (surfaces and speeds), if it has one below and above.
  std::optional<SlipWalls> slip_walls() const;
  TubeMeasurement measure_tube();
  // The contact lines the contact-line friction acts on (empty without it).
  const ContactLineTracker<Dim>& contact_lines() const { return contact_lines_; }
  // When the run ends: /time/t_max, or earlier where a substrate's travel ends.
  double t_end() const;
  void write_vtk(const std::string& path) const;

 private:
  void build_particles();
  void set_periodic_x(const std::array<double, 2>& x);
  void prepare_forces();
  void compute_pressure();
  void advance_density(double dt);
  template <class Real>
  void pair_loops(PackedParticles<Dim, Real>& q, bool density);
  int threads() const;
  void start_solid_motion();
  void compute_virial_pressure(const std::vector<std::uint32_t>& which);
  V liquid_centroid() const;
  void compute_kernel_sum();
  template <class Weight>
  void kernel_sum(Weight weight, std::vector<double>& out);
  bool check_state(Termination& why, std::string& detail);
  bool check_guards(Termination& why, std::string& detail);
  void measure_extremes();
  std::string state_text() const;
  void update_maxima();
  void apply_contact_line_friction();

  Scene scene_;
  Particles<Dim> p_;
  CellList<Dim> cells_;
  GaussianKernel<Dim> kernel_;
  TaitEos eos_;
  ForceContext force_context_;
  PreparedForces forces_;  // the scene's force models, prepared (force_models.hpp)
  PreparedPairLaw law_;    // the pair force's law and strengths, for the virial
  PairStrengths alpha_;
  PairLoopSetup setup_;
  PackedParticles<Dim, double> packed_d_;
  PackedParticles<Dim, float> packed_f_;
  PhaseTimes times_;
  std::vector<double> drho_;
  double search_radius_ = 0, h_ = 0;
  double t_ = 0, dt_ = 0;
  long steps_ = 0;
  double v_max_ = 0, a_max_ = 0;
  V domain_lo_, domain_hi_;
  // A solid block's extent at t = 0, its velocity once it moves, and how far it
  // has moved; ids [id_begin, id_end) are its particles.
  struct SolidRegion {
    V lo = V::Zero(), hi = V::Zero(), v = V::Zero(), offset = V::Zero();
    double start = 0, ramp = 0, factor = 0;  // velocity = factor * v
    bool moving = false;
    std::uint32_t id_begin = 0, id_end = 0;
    V lo_now() const { return lo + offset; }
    V hi_now() const { return hi + offset; }
  };
  WallFrames<Dim> wall_frames_;  // by id, where a wall model needs them (else empty)
  ContactLineTracker<Dim> contact_lines_;
  double t_positions_ = 0;  // the time of the positions the forces are evaluated at
  std::vector<SolidRegion> solids_;
  std::vector<std::string> warnings_;
  // Extremes over the steps so far (stability guards and the run's diagnostics).
  double dt_max_ = 0, dt_min_ = kInf, max_mach_ = 0, max_compression_ = 0;
  // Adaptive steps by the limit that set dt (sound, force, viscous): which CFL
  // term binds is what a time-step lever has to move.
  std::array<long, 3> dt_bound_{};
  double mach_now_ = 0, compression_now_ = 0;  // this step's, recorded with each sample
  std::size_t most_compressed_ = 0;
  bool dt_warned_ = false;
  Termination fail_reason_ = Termination::time_limit;
  std::string fail_detail_;
};

}  // namespace dca::core
