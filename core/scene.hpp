// A Scene is the complete, typed description of one run: material, resolution,
// the forces it turns on (by name), geometry, time stepping, probes, stop rule
// and output. SI units; 2D quantities are per unit depth.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "core/forces/force_models.hpp"
#include "core/options.hpp"
#include "core/params.hpp"
#include "core/probes/registry.hpp"
#include "core/types.hpp"

namespace dca::core {

struct Material {
  double rho0, sound_speed, chi, eta, p_floor;
  static constexpr std::array<ParamSpec<Material>, 5> kParams{{
      {"rho0", "kg/m^3", 997.0, 0.0, 1e5, true, false, "reference density", &Material::rho0},
      {"sound_speed", "m/s", 3.0, 0.0, 1e5, true, false, "artificial sound speed c",
       &Material::sound_speed},
      {"chi", "-", 7.0, 1.0, 20.0, false, false, "Tait exponent", &Material::chi},
      {"eta", "Pa s", 0.04, 0.0, 1e3, true, false, "bulk viscosity for Ca and Eq. 18 (not a force)",
       &Material::eta},
      {"p_floor", "Pa", -1e9, -1e9, 0.0, false, false,
       "lower bound on the EOS pressure (-1e9 = none; 0 = no tension)", &Material::p_floor},
  }};
};

struct Resolution {
  double L0, h_over_L0;
  static constexpr std::array<ParamSpec<Resolution>, 2> kParams{{
      {"L0", "m", 2.5e-5, 0.0, 1.0, true, false, "initial particle spacing", &Resolution::L0},
      {"h_over_L0", "-", 3.0, 0.0, 10.0, true, false, "smoothing length h / L0",
       &Resolution::h_over_L0},
  }};
  double h() const { return h_over_L0 * L0; }
};

enum class KernelType { gaussian };
inline constexpr EnumOption<KernelType, 1> kKernelTypeOption{
    "kernel.type",
    "kernel",
    "the SPH kernel",
    {{{"gaussian", KernelType::gaussian, "W = sigma exp(-r^2/h^2), cut at cutoff_over_h h"}}}};

enum class KernelCutoff { truncated, smooth };
inline constexpr EnumOption<KernelCutoff, 2> kKernelCutoffOption{
    "kernel.cutoff",
    "kernel cut-off",
    "how the kernel ends at cutoff_over_h h",
    {{{"truncated", KernelCutoff::truncated,
       "W and grad W jump to zero at r_c (the paper's Gaussian, as PySPH)"},
      {"smooth", KernelCutoff::smooth,
       "W and grad W shifted to reach zero at r_c, renormalised (no cut-off ties)"}}}};

struct KernelSpec {
  KernelType type = KernelType::gaussian;  // only the Gaussian drives the SPH sums for now
  KernelCutoff cutoff = KernelCutoff::truncated;
  double cutoff_over_h;
  static constexpr std::array<ParamSpec<KernelSpec>, 1> kParams{{
      {"cutoff_over_h", "-", 3.0, 1.0, 6.0, false, false, "kernel cut-off r_c / h",
       &KernelSpec::cutoff_over_h},
  }};
};

// Speed levers of the pair loops (bench/README.md has their measured cost and
// error). cells_per_radius changes only the order of summation; pair_precision
// "float" evaluates the pair terms in single precision (positions relative to
// the grid origin) and accumulates each particle's sums in float too.
enum class Precision { double_, float_ };
inline constexpr EnumOption<Precision, 2> kPrecisionOption{
    "numerics.pair_precision",
    "precision",
    "arithmetic of the pair terms and their per-particle sums",
    {{{"double", Precision::double_, "double precision"},
      {"float", Precision::float_, "single precision (positions relative to the grid origin)"}}}};
// mass_scaling k (inertia scaling for the Stokes regime): rho0 -> k rho0,
// c -> c / sqrt(k) (so c^2 rho0 and the pressures stay), g -> g / k (rho g
// stays), Monaghan alpha -> alpha / sqrt(k) (its viscosity rho alpha h c / 8
// stays). Every force is unchanged and every acceleration falls by k, so a
// creeping flow is the same while the stable dt grows by sqrt(k); inertia
// (Re) grows by k, and the run warns when the scaled Re of the substrate
// motion exceeds 0.1.
struct NumericsSpec {
  double cells_per_radius, mass_scaling;
  Precision pair_precision = Precision::double_;
  static constexpr std::array<ParamSpec<NumericsSpec>, 2> kParams{{
      {"cells_per_radius", "-", 2.0, 1.0, 2.0, false, true,
       "neighbour cells per search radius (1: cells of the radius, 2: of half of it)",
       &NumericsSpec::cells_per_radius},
      {"mass_scaling", "-", 1.0, 1.0, 1e8, false, false,
       "inertia scaling k for creeping flow (1 = off); dt grows by sqrt(k), Re by k",
       &NumericsSpec::mass_scaling},
  }};
};
// Guards that stop a run with a diagnosed reason rather than let it end with a
// garbage result. Weakly compressible SPH holds the density within about the
// Mach number squared of rho0 (Monaghan 1994, J. Comput. Phys. 110, 399: c >=
// 10 V_max gives ~1 %). A lattice start is far from that for a few ms (the
// quick droplet: V_max/c 0.72 and 37 % compression at its peak, 7 % and 0.001
// once round), so the Mach bound is judged on the run's second half and the
// density bound stops only a breakdown (default: a liquid particle at twice
// rho0, density_error). An adaptive dt that falls orders of magnitude below
// its largest value so far means accelerations diverge (dt_collapsed).
struct StabilitySpec {
  double max_compression, min_dt_ratio, max_mach;
  static constexpr std::array<ParamSpec<StabilitySpec>, 3> kParams{{
      {"max_compression", "-", 1.0, 0.0, 10.0, true, false,
       "largest (rho - rho0) / rho0 of a liquid particle before the run stops (density_error)",
       &StabilitySpec::max_compression},
      {"min_dt_ratio", "-", 1e-3, 0.0, 1.0, false, false,
       "adaptive dt / the run's largest dt so far below which it stops (dt_collapsed; 0 = off)",
       &StabilitySpec::min_dt_ratio},
      {"max_mach", "-", 0.1, 0.0, 10.0, true, false,
       "V_max / c above which the run warns: median over the run's second half, or the substrate "
       "speed (weak compressibility needs c >= 10 V_max)",
       &StabilitySpec::max_mach},
  }};
};
// An axis-aligned block of particles on a square lattice of spacing L0;
// cell centres at origin + (k + 1/2) L0.
struct Block {
  Phase phase = Phase::liquid;
  std::array<double, 3> origin{0, 0, 0};
  std::array<int, 3> cells{1, 1, 1};
  std::array<double, 3> velocity{0, 0, 0};
  // Given by size (m per axis; cells = size / L0) rather than by cells: written
  // back as given, so that --set resolution.L0 keeps the physical scene.
  std::optional<std::array<double, 2>> size;
  double start_time = 0;  // a solid block rests until then, then moves at velocity
  double ramp = 0;        // ... reached linearly over this time after start_time
};

// The capillary tube's moving substrate (docs/model.md scene 3): solid block `block`
// rests for `settle` seconds while the meniscus forms, then moves up (advancing)
// or down (receding) at `speed` for `travel`; the run ends there (or at
// /time/t_max if that is earlier). A receding run starts with the substrate and
// the liquid raised by `travel`, so both directions sweep the same stretch of wall.
enum class Direction { advancing, receding };
inline constexpr EnumOption<Direction, 2> kDirectionOption{
    "substrate.direction",
    "direction",
    "which way the substrate moves",
    {{{"advancing", Direction::advancing, "up: the liquid advances over the wall"},
      {"receding", Direction::receding, "down: the liquid recedes (starts raised by travel)"}}}};
struct SubstrateSpec {
  double block, speed, travel, settle, ramp;
  Direction direction = Direction::advancing;
  static constexpr std::array<ParamSpec<SubstrateSpec>, 5> kParams{{
      {"block", "-", 0.0, 0.0, 1e6, false, true, "index of the solid block that moves",
       &SubstrateSpec::block},
      {"speed", "m/s", 0.0, 0.0, 100.0, false, false, "substrate speed v", &SubstrateSpec::speed},
      {"travel", "m", 1.2e-3, 0.0, 1.0, true, false, "distance the substrate moves",
       &SubstrateSpec::travel},
      {"settle", "s", 0.005, 0.0, 100.0, false, false,
       "time at rest before the substrate moves (meniscus forms)", &SubstrateSpec::settle},
      {"ramp", "s", 0.0, 0.0, 100.0, false, false,
       "the speed rises linearly from 0 over this time (0 = at once)", &SubstrateSpec::ramp},
  }};
  double sign() const { return direction == Direction::advancing ? 1.0 : -1.0; }
  // When the substrate's travel ends; infinite for a substrate at rest.
  // (a ramp covers half the distance a full-speed start would).
  double end_time() const { return speed > 0 ? settle + travel / speed + 0.5 * ramp : kInf; }
};

struct TimeSpec {
  double dt;  // 0 = adaptive (CFL)
  double cfl_sound, cfl_force, cfl_viscous, t_max, max_steps, relax, relax_tau;
  static constexpr std::array<ParamSpec<TimeSpec>, 8> kParams{{
      {"dt", "s", 0.0, 0.0, 1.0, false, false, "fixed time step; 0 = adaptive CFL", &TimeSpec::dt},
      {"cfl_sound", "-", 0.25, 0.0, 1.0, true, false, "dt <= cfl_sound h / (c + v_max)",
       &TimeSpec::cfl_sound},
      {"cfl_force", "-", 0.25, 0.0, 1.0, true, false, "dt <= cfl_force sqrt(h / a_max)",
       &TimeSpec::cfl_force},
      {"cfl_viscous", "-", 0.125, 0.0, 1.0, true, false, "dt <= cfl_viscous h^2 / nu",
       &TimeSpec::cfl_viscous},
      {"t_max", "s", 0.02, 0.0, 1e3, true, false, "simulated time limit", &TimeSpec::t_max},
      {"max_steps", "-", 1e9, 1.0, 1e12, false, true, "step limit", &TimeSpec::max_steps},
      {"relax", "s", 0.0, 0.0, 1e3, false, false,
       "gentle start: damp liquid velocities until this time (0 = off)", &TimeSpec::relax},
      {"relax_tau", "s", 5e-6, 0.0, 1e3, true, false,
       "gentle start: velocities decay as exp(-t / relax_tau) while relaxing",
       &TimeSpec::relax_tau},
  }};
};

// Stop when the windowed mean of gamma changes by less than rel_tol between two
// consecutive windows and fluctuates within the last window by less than rel_std
// (standard deviation / mean), after t_min, with the shape error below max_shape_error.
struct SteadySpec {
  double window, rel_tol, rel_std, t_min, max_shape_error;
  static constexpr std::array<ParamSpec<SteadySpec>, 5> kParams{{
      {"window", "s", 2e-3, 0.0, 1e3, true, false, "averaging window", &SteadySpec::window},
      {"rel_tol", "-", 0.01, 0.0, 1.0, true, false, "relative change between windows",
       &SteadySpec::rel_tol},
      {"rel_std", "-", 0.02, 0.0, 1.0, true, false, "std / mean within the last window",
       &SteadySpec::rel_std},
      {"t_min", "s", 4e-3, 0.0, 1e3, false, false, "earliest stop", &SteadySpec::t_min},
      {"max_shape_error", "-", 0.02, 0.0, 1.0, true, false, "shape error required",
       &SteadySpec::max_shape_error},
  }};
};

struct VtkSpec {
  double every;  // s of simulated time; 0 = off
  std::string dir = "out/vtk";
  static constexpr std::array<ParamSpec<VtkSpec>, 1> kParams{{
      {"every", "s", 0.0, 0.0, 1e3, false, false, "output interval; 0 = off", &VtkSpec::every},
  }};
};

// How density is obtained. summation: Eq. 8, rho_i = sum_j m_j W_ij (the paper's
// choice; free-surface particles see a kernel deficit, so they read a low
// density and, through the EOS, a tension). continuity: d rho_i / dt =
// sum_j m_j v_ij . grad_i W_ij (Monaghan 1992), which has no free-surface deficit.
enum class DensityMethod { summation, continuity };
inline constexpr EnumOption<DensityMethod, 2> kDensityOption{
    "density",
    "density method",
    "how density is obtained",
    {{{"summation", DensityMethod::summation, "Eq. 8, rho_i = sum_j m_j W_ij (the paper)"},
      {"continuity", DensityMethod::continuity, "d rho_i/dt = sum_j m_j v_ij . grad_i W_ij"}}}};

struct Scene {
  std::string name = "scene";
  int dimension = 2;
  Material material = with_defaults<Material>();
  Resolution resolution = with_defaults<Resolution>();
  KernelSpec kernel = with_defaults<KernelSpec>();
  NumericsSpec numerics = with_defaults<NumericsSpec>();
  DensityMethod density = DensityMethod::summation;
  Forces forces;
  std::vector<Block> blocks;
  TimeSpec time = with_defaults<TimeSpec>();
  std::optional<ProbeSpec> probe_spec;  // /probes/<key>: at most one (core/probes/registry.hpp)
  std::optional<SubstrateSpec> substrate;
  std::optional<SteadySpec> steady;
  VtkSpec vtk = with_defaults<VtkSpec>();
  double domain_margin = 10.0;  // particles farther than this many extents escape
  // Periodic along x over [lo, hi) (m): no free ends; every block within it.
  std::optional<std::array<double, 2>> periodic_x;
  StabilitySpec stability = with_defaults<StabilitySpec>();
  // Liquid particles start displaced by up to jitter * L0 per axis (uniform, a
  // fixed function of seed and particle index): repeats of a study differ
  // only through the seed, since a run is otherwise deterministic.
  double jitter = 0.0;
  int seed = 0;
  unsigned threads = 0;  // OpenMP threads; 0 = runtime default

  // The probe's spec if the scene's probe is a T, else null.
  template <class T>
  const T* probe() const {
    return probe_spec ? std::get_if<T>(&*probe_spec) : nullptr;
  }
  template <class T>
  T* probe() {
    return probe_spec ? std::get_if<T>(&*probe_spec) : nullptr;
  }
};

}  // namespace dca::core
