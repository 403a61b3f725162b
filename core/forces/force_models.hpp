// The force models a scene can turn on, by key under /forces: the one list that
// drives parsing (core/scene_io/scene_json.cpp), the scene's JSON
// (scene_to_json.cpp), `dca params`, preparation (core/simulation.cpp) and the
// fused pair loop (core/pair_loops_impl.hpp). A new force is its file
// (force_model.hpp says what it holds), its member of Forces and its entry in
// ForceModels. The list's order is the order of the terms in the fused loop,
// which is part of the results bit for bit: the pressure before the artificial
// viscosity (both in the kernel coefficient), the pair force before the wall
// repulsion (both in the coefficient of x_ij), gravity before the interfacial
// force's finish.
#pragma once

#include <optional>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/forces/artificial_viscosity.hpp"
#include "core/forces/contact_line_friction.hpp"
#include "core/forces/contact_line_pinning.hpp"
#include "core/forces/force_model.hpp"
#include "core/forces/gravity.hpp"
#include "core/forces/interfacial_viscosity.hpp"
#include "core/forces/laminar_viscosity.hpp"
#include "core/forces/pair_force.hpp"
#include "core/forces/pressure.hpp"
#include "core/forces/wall_repulsion.hpp"

namespace dca::core {

// The forces of a scene, each by its key; absent = off. The pressure term is on
// unless a scene leaves /forces/pressure out (tests build scenes without it).
struct Forces {
  std::optional<Pressure> pressure = Pressure{};
  std::optional<ArtificialViscosity> artificial_viscosity;
  std::optional<LaminarViscosity> laminar_viscosity;  // at most one bulk viscosity
  std::optional<PairForce> pair_force;
  std::optional<WallRepulsion> wall_repulsion;
  std::optional<Gravity> gravity;
  std::optional<InterfacialViscosity> interfacial_viscosity;
  std::optional<ContactLineFriction> contact_line_friction;  // after the pair loop
  std::optional<ContactLinePinning> contact_line_pinning;    // after the pair loop
};

template <class M, std::optional<M> Forces::*Field>
struct ForceEntry {
  using Model = M;
  static constexpr auto field = Field;
};

// What the run holds for a model: its Prepared, or nothing where it is off
// (kAlwaysOn models: a value-initialised Prepared where the scene has none).
template <class M>
constexpr bool always_on() {
  if constexpr (requires { M::kAlwaysOn; })
    return M::kAlwaysOn;
  else
    return false;
}
template <class M>
using RuntimeOf =
    std::conditional_t<always_on<M>(), typename M::Prepared, std::optional<typename M::Prepared>>;

template <class... E>
struct ModelList {
  static constexpr std::size_t size = sizeof...(E);
  // f.template operator()<Entry>() for each entry, in order.
  template <class F>
  static void for_each(F&& f) {
    (f.template operator()<E>(), ...);
  }
  using Prepared = std::tuple<RuntimeOf<typename E::Model>...>;
};

using ForceModels = ModelList<ForceEntry<Pressure, &Forces::pressure>,
                              ForceEntry<ArtificialViscosity, &Forces::artificial_viscosity>,
                              ForceEntry<LaminarViscosity, &Forces::laminar_viscosity>,
                              ForceEntry<PairForce, &Forces::pair_force>,
                              ForceEntry<WallRepulsion, &Forces::wall_repulsion>,
                              ForceEntry<Gravity, &Forces::gravity>,
                              ForceEntry<InterfacialViscosity, &Forces::interfacial_viscosity>,
                              ForceEntry<ContactLineFriction, &Forces::contact_line_friction>,
                              ForceEntry<ContactLinePinning, &Forces::contact_line_pinning>>;

// The prepared runtime state of every model, in list order.
using PreparedForces = ForceModels::Prepared;

template <class M>
bool model_active(const M& m) {
  if constexpr (requires { m.active(); })
    return m.active();
  else
    return true;
}

inline PreparedForces prepare_forces(const Forces& forces, const ForceContext& ctx) {
  PreparedForces out;
  auto one = [&]<class E, std::size_t I>() {
    using M = typename E::Model;
    const auto& spec = forces.*E::field;
    auto& slot = std::get<I>(out);
    if constexpr (always_on<M>()) {
      if (spec) slot = spec->prepare(ctx);
    } else {
      if (spec && model_active(*spec)) slot = spec->prepare(ctx);
    }
  };
  [&]<class... E, std::size_t... I>(ModelList<E...>*, std::index_sequence<I...>) {
    (one.template operator()<E, I>(), ...);
  }(static_cast<ForceModels*>(nullptr), std::make_index_sequence<ForceModels::size>{});
  return out;
}

// Calls f with every enabled form of the prepared forces, in list order.
template <class F>
void for_each_form(const PreparedForces& forces, F&& f) {
  std::apply([&](const auto&... rt) { (visit_forms(rt, f), ...); }, forces);
}

// Two models of one exclusive group that a scene turns on (the earlier in the
// list first), by key; empty where there are none.
inline std::pair<std::string_view, std::string_view> exclusive_clash(const Forces& forces) {
  std::vector<std::pair<std::string_view, std::string_view>> on;  // group, key
  std::pair<std::string_view, std::string_view> clash;
  ForceModels::for_each([&]<class E>() {
    using M = typename E::Model;
    if constexpr (requires { M::kExclusive; }) {
      if (!(forces.*E::field) || !clash.first.empty()) return;
      for (const auto& [group, key] : on)
        if (group == M::kExclusive) clash = {key, M::kKey};
      on.emplace_back(M::kExclusive, M::kKey);
    }
  });
  return clash;
}

}  // namespace dca::core
