#include "core/pair_loops_impl.hpp"

namespace dca::core {
template void density_loop<2, double>(const CellList<2>&, const PackedParticles<2, double>&,
                                      const PairLoopSetup&, PairScratch<2, double>&,
                                      std::vector<double>&);
template void force_loop<2, double>(const CellList<2>&, const PackedParticles<2, double>&,
                                    const PairLoopSetup&, const PreparedForces&,
                                    PairScratch<2, double>&, std::vector<Vec<2>>&);
}  // namespace dca::core
