// dca params: every scene parameter with its unit, default and allowed range.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/verbs.hpp"
#include "core/options.hpp"
#include "core/scene.hpp"
#include "core/scene_io/aliases.hpp"

using nlohmann::json;

namespace dca::cli {
namespace {

template <class T>
void print_params(const char* section, json& out, bool table) {
  for (const auto& spec : T::kParams) {
    if (table)
      std::printf("  %-40s %-8s %-12g %-22s %s\n",
                  (std::string(section) + "." + std::string(spec.name)).c_str(),
                  std::string(spec.unit).c_str(), spec.def, spec.range_text().c_str(),
                  std::string(spec.description).c_str());
    out.push_back({{"key", std::string(section) + "." + std::string(spec.name)},
                   {"unit", spec.unit},
                   {"default", spec.def},
                   {"range", spec.range_text()},
                   {"description", spec.description}});
  }
}

// Every scene parameter from the models' own declarations: the same tables
// drive parsing and validation, so this list cannot drift from what is accepted.
int cmd_params(const Common& c) {
  using namespace dca::core;
  json out = json::array();
  const bool t = !c.json_out;
  if (t)
    std::printf("  %-40s %-8s %-12s %-22s %s\n", "key", "unit", "default", "allowed",
                "description");
  print_params<Material>("material", out, t);
  print_params<Resolution>("resolution", out, t);
  print_params<KernelSpec>("kernel", out, t);
  print_params<NumericsSpec>("numerics", out, t);
  print_params<StabilitySpec>("stability", out, t);
  // The force models of the list (core/forces/force_models.hpp), each its tables.
  ForceModels::for_each([&]<class E>() {
    using M = typename E::Model;
    auto table = [&]<class T>(const std::string& section) {
      print_params<T>(section.c_str(), out, t);
    };
    if constexpr (requires { M::for_each_table(table); })
      M::for_each_table(table);
    else
      table.template operator()<M>("forces." + std::string(M::kKey));
  });
  print_params<SubstrateSpec>("substrate", out, t);
  print_params<TimeSpec>("time", out, t);
  for_each_probe([&](auto tag) {
    using Spec = typename decltype(tag)::type;
    print_params<Spec>(("probes." + std::string(Spec::kKey)).c_str(), out, t);
  });
  print_params<SteadySpec>("stop.steady", out, t);
  print_params<VtkSpec>("output.vtk", out, t);
  // Enumerated options and short names: the tables parsing and --set read.
  if (t) std::printf("\nenumerated options (the first value is the default):\n");
  for (const auto& o : scene_options()) {
    json values = json::array();
    if (t) std::printf("  %-40s %s\n", o.key.c_str(), o.description.c_str());
    for (const auto& [name, description] : o.values) {
      if (t) std::printf("      %-36s %s\n", name.c_str(), description.c_str());
      values.push_back({{"name", name}, {"description", description}});
    }
    out.push_back({{"key", o.key},
                   {"default", o.default_name},
                   {"allowed", values},
                   {"description", o.description}});
  }
  if (t) std::printf("\nshort names (--set NAME=VALUE and study specs):\n");
  for (const auto& a : scene_aliases()) {
    if (t) std::printf("  %-40s %s\n", std::string(a.name).c_str(), std::string(a.path).c_str());
    out.push_back({{"alias", a.name}, {"key", a.path}});
  }
  if (c.json_out) std::cout << out.dump(2) << "\n";
  return 0;
}

}  // namespace

Verb add_params(CLI::App& app, Common& c) {
  auto* prm =
      app.add_subcommand("params", "list every scene parameter: unit, default, allowed range");
  add_common(prm, c);
  return {prm, [&c] { return cmd_params(c); }};
}

}  // namespace dca::cli
