// Particle output as legacy VTK polydata (ParaView opens .vtk directly; a
// .vtk.series file beside the frames gives it the time axis).
#pragma once

#include <string>
#include <vector>

#include "core/particles.hpp"

namespace dca::core {

template <int Dim>
void write_vtk_points(const Particles<Dim>& p, const std::string& path);

// Writes the ParaView series index for frames (file name, time) into `path`.
void write_vtk_series(const std::string& path,
                      const std::vector<std::pair<std::string, double>>& frames);

}  // namespace dca::core
