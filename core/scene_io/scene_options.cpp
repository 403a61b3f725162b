// The list of every enumerated scene option: one entry per table, in the
// order of the scene's sections. A new option is its table plus a line here.
#include "core/forces/interfacial_viscosity.hpp"
#include "core/forces/pair_force.hpp"
#include "core/options.hpp"
#include "core/scene.hpp"
#include "core/types.hpp"

namespace dca::core {

const std::vector<OptionInfo>& scene_options() {
  static const std::vector<OptionInfo> options{
      describe(kKernelTypeOption), describe(kKernelCutoffOption),      describe(kPrecisionOption),
      describe(kDensityOption),    describe(kWallPressureOption),      describe(kViscousWallOption),
      describe(kPairLawOption),    describe(kInterfacialWeightOption), describe(kPhaseOption),
      describe(kDirectionOption),
  };
  return options;
}

}  // namespace dca::core
