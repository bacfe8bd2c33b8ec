#include "core/vtk.h"

#include <cstdio>
#include <fstream>

#include "core/error.h"
#include "core/json.h"

namespace panto {

void write_vts(const std::filesystem::path& path, int ni, int nj, const std::vector<Eigen::Vector2d>& nodes,
               const std::vector<VtsField>& fields) {
  PANTO_CHECK(nodes.size() == std::size_t((ni + 1) * (nj + 1)), "vts node count");
  std::string s;
  s.reserve(nodes.size() * 60);
  char buf[96];
  s += "<?xml version=\"1.0\"?>\n<VTKFile type=\"StructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n";
  std::snprintf(buf, sizeof buf, "<StructuredGrid WholeExtent=\"0 %d 0 %d 0 0\">\n<Piece Extent=\"0 %d 0 %d 0 0\">\n", ni,
                nj, ni, nj);
  s += buf;
  s += "<CellData>\n";
  for (const auto& f : fields) {
    PANTO_CHECK(f.values.size() == std::size_t(ni * nj * f.components), "vts field size of " + f.name);
    std::snprintf(buf, sizeof buf, "<DataArray type=\"Float64\" Name=\"%s\" NumberOfComponents=\"%d\" format=\"ascii\">\n",
                  f.name.c_str(), f.components == 1 ? 1 : 3);
    s += buf;
    for (std::size_t c = 0; c < std::size_t(ni * nj); ++c) {
      if (f.components == 1) {
        std::snprintf(buf, sizeof buf, "%.9g\n", f.values[c]);
      } else {
        std::snprintf(buf, sizeof buf, "%.9g %.9g 0\n", f.values[2 * c], f.values[2 * c + 1]);
      }
      s += buf;
    }
    s += "</DataArray>\n";
  }
  s += "</CellData>\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const auto& x : nodes) {
    std::snprintf(buf, sizeof buf, "%.12g %.12g 0\n", x.x(), x.y());
    s += buf;
  }
  s += "</DataArray>\n</Points>\n</Piece>\n</StructuredGrid>\n</VTKFile>\n";
  write_text_atomic(path, s);
}

void write_pvd(const std::filesystem::path& path, const std::vector<std::tuple<double, std::string, int>>& entries) {
  std::string s = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  char buf[512];
  for (const auto& [t, file, part] : entries) {
    std::snprintf(buf, sizeof buf, "<DataSet timestep=\"%.9g\" part=\"%d\" file=\"%s\"/>\n", t, part, file.c_str());
    s += buf;
  }
  s += "</Collection>\n</VTKFile>\n";
  write_text_atomic(path, s);
}

}  // namespace panto
