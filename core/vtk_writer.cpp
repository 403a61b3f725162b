#include "core/vtk_writer.hpp"

#include <fstream>
#include <stdexcept>

namespace dca::core {

template <int Dim>
void write_vtk_points(const Particles<Dim>& p, const std::string& path) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write VTK file " + path);
  const std::size_t n = p.size();
  f << "# vtk DataFile Version 3.0\ndca particles\nASCII\nDATASET POLYDATA\n";
  f << "POINTS " << n << " double\n";
  f.precision(9);
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < 3; ++d) f << (d < Dim ? p.x[i][d] : 0.0) << (d < 2 ? ' ' : '\n');
  }
  f << "VERTICES " << n << ' ' << 2 * n << '\n';
  for (std::size_t i = 0; i < n; ++i) f << "1 " << i << '\n';
  f << "POINT_DATA " << n << "\nVECTORS velocity double\n";
  for (std::size_t i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) f << (d < Dim ? p.v[i][d] : 0.0) << (d < 2 ? ' ' : '\n');
  auto scalar = [&](const char* name, auto get) {
    f << "SCALARS " << name << " double 1\nLOOKUP_TABLE default\n";
    for (std::size_t i = 0; i < n; ++i) f << get(i) << '\n';
  };
  scalar("density", [&](std::size_t i) { return p.rho[i]; });
  scalar("pressure", [&](std::size_t i) { return p.p[i]; });
  scalar("phase", [&](std::size_t i) { return static_cast<double>(p.phase[i]); });
  scalar("id", [&](std::size_t i) { return static_cast<double>(p.id[i]); });
}

void write_vtk_series(const std::string& path,
                      const std::vector<std::pair<std::string, double>>& frames) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write VTK series file " + path);
  f << "{\n  \"file-series-version\" : \"1.0\",\n  \"files\" : [\n";
  f.precision(12);
  for (std::size_t k = 0; k < frames.size(); ++k)
    f << "    { \"name\" : \"" << frames[k].first << "\", \"time\" : " << frames[k].second << " }"
      << (k + 1 < frames.size() ? ",\n" : "\n");
  f << "  ]\n}\n";
}

template void write_vtk_points<2>(const Particles<2>&, const std::string&);
template void write_vtk_points<3>(const Particles<3>&, const std::string&);

}  // namespace dca::core
