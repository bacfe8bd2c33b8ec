#include "render/vts_reader.h"

#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace panto::render {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const fs::path& path, const std::string& what) {
  throw std::runtime_error("VTS file " + path.string() + ": " + what);
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Value of attribute `name` in the tag text, or "".
std::string attribute(const std::string& tag, const std::string& name) {
  const std::string key = " " + name + "=\"";
  const auto a = tag.find(key);
  if (a == std::string::npos) return "";
  const auto b = tag.find('"', a + key.size());
  return b == std::string::npos ? "" : tag.substr(a + key.size(), b - a - key.size());
}

struct Array {
  std::string name;
  int components = 1;
  std::vector<double> values;
};

// DataArrays between `begin` and `end` in the text.
std::vector<Array> arrays(const fs::path& path, const std::string& text, std::size_t begin, std::size_t end) {
  std::vector<Array> out;
  for (std::size_t pos = text.find("<DataArray", begin); pos != std::string::npos && pos < end;
       pos = text.find("<DataArray", pos + 1)) {
    const auto tag_end = text.find('>', pos);
    const auto close = text.find("</DataArray>", tag_end);
    if (tag_end == std::string::npos || close == std::string::npos) fail(path, "unterminated DataArray");
    const std::string tag = text.substr(pos, tag_end - pos);
    Array a;
    a.name = attribute(tag, "Name");
    const std::string nc = attribute(tag, "NumberOfComponents");
    a.components = nc.empty() ? 1 : std::atoi(nc.c_str());
    const std::string format = attribute(tag, "format");
    if (format != "ascii")
      fail(path, "DataArray \"" + a.name + "\" format = \"" + format + "\": only ascii is supported");
    const char* p = text.c_str() + tag_end + 1;
    const char* stop = text.c_str() + close;
    while (p < stop) {
      char* next = nullptr;
      const double v = std::strtod(p, &next);
      if (next == p) break;
      a.values.push_back(v);
      p = next;
    }
    out.push_back(std::move(a));
  }
  return out;
}

}  // namespace

Block2D read_vts_block(const fs::path& path) {
  if (!fs::is_regular_file(path)) fail(path, "not found");
  const std::string text = slurp(path);
  if (text.find("type=\"StructuredGrid\"") == std::string::npos) fail(path, "not a VTK StructuredGrid file");
  const auto grid_tag = text.find("<StructuredGrid");
  const std::string extent = attribute(text.substr(grid_tag, text.find('>', grid_tag) - grid_tag), "WholeExtent");
  int e[6] = {0, 0, 0, 0, 0, 0};
  std::istringstream es(extent);
  for (int& v : e) es >> v;
  if (!es) fail(path, "WholeExtent = \"" + extent + "\": expected six integers");
  if (e[5] != e[4]) fail(path, "WholeExtent = \"" + extent + "\": expected one k layer (2D)");
  Block2D b;
  b.name = path.stem().string();
  b.ni = e[1] - e[0] + 1;
  b.nj = e[3] - e[2] + 1;
  const std::size_t nodes = std::size_t(b.ni) * std::size_t(b.nj), cells = std::size_t(b.cells());

  const auto points = text.find("<Points>");
  if (points == std::string::npos) fail(path, "no <Points>");
  const auto pts = arrays(path, text, points, text.find("</Points>", points));
  if (pts.empty() || pts[0].values.size() != 3 * nodes)
    fail(path, "Points: expected " + std::to_string(3 * nodes) + " coordinates");
  b.x_m.resize(nodes);
  b.y_m.resize(nodes);
  for (std::size_t n = 0; n < nodes; ++n) {
    b.x_m[n] = pts[0].values[3 * n];
    b.y_m[n] = pts[0].values[3 * n + 1];
  }

  static const std::map<std::string, std::string> kNames = {
      {"p", "p_m2ps2"},        {"vorticity", "vorticity_1ps"}, {"Q", "q_criterion_1ps2"},
      {"k", "k_m2ps2"},        {"omega", "omega_1ps"},         {"nut", "nu_t_m2ps"}};
  for (const char* section : {"CellData", "PointData"}) {
    const auto begin = text.find(std::string("<") + section);
    if (begin == std::string::npos) continue;
    const auto end = text.find(std::string("</") + section, begin);
    const FieldLocation where = section[0] == 'C' ? FieldLocation::kCell : FieldLocation::kNode;
    const std::size_t count = where == FieldLocation::kCell ? cells : nodes;
    for (Array& a : arrays(path, text, begin, end)) {
      if (a.components < 1 || a.values.size() != count * std::size_t(a.components))
        fail(path, std::string(section) + " \"" + a.name + "\": " + std::to_string(a.values.size()) +
                       " values, expected " + std::to_string(count) + " × " + std::to_string(a.components));
      if (a.name == "cellType" && where == FieldLocation::kCell) {
        b.cell_type.resize(cells);
        for (std::size_t c = 0; c < cells; ++c)
          b.cell_type[c] = a.values[c] == 0 ? CellType::kHole : a.values[c] == 1 ? CellType::kField : CellType::kFringe;
        continue;
      }
      if (a.name == "U" && a.components >= 2) {
        Field2D u{"u_mps", where, std::vector<double>(count)}, v{"v_mps", where, std::vector<double>(count)};
        for (std::size_t n = 0; n < count; ++n) {
          u.values[n] = a.values[std::size_t(a.components) * n];
          v.values[n] = a.values[std::size_t(a.components) * n + 1];
        }
        b.set_field(std::move(u));
        b.set_field(std::move(v));
        continue;
      }
      const auto renamed = kNames.find(a.name);
      const std::string name = renamed == kNames.end() ? a.name : renamed->second;
      if (a.components == 1) {
        b.set_field({name, where, std::move(a.values)});
      } else {
        for (int k = 0; k < a.components; ++k) {
          Field2D f{name + "_" + std::to_string(k), where, std::vector<double>(count)};
          for (std::size_t n = 0; n < count; ++n) f.values[n] = a.values[std::size_t(a.components) * n + std::size_t(k)];
          b.set_field(std::move(f));
        }
      }
    }
  }
  b.validate();
  return b;
}

std::optional<fs::path> last_pvd_dataset(const fs::path& pvd_path) {
  const std::string text = slurp(pvd_path);
  std::optional<fs::path> last;
  for (std::size_t pos = text.find("<DataSet"); pos != std::string::npos; pos = text.find("<DataSet", pos + 1)) {
    const std::string file = attribute(text.substr(pos, text.find('>', pos) - pos), "file");
    if (!file.empty()) last = pvd_path.parent_path() / file;
  }
  return last;
}

}  // namespace panto::render
