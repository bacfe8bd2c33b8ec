#include "core/vtk.h"

#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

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

// ---- ImageData (.vti)

namespace {

static_assert(std::endian::native == std::endian::little, "the .vti writer stores the host's bytes as LittleEndian");

const char* vti_type_name(VtiType t) {
  switch (t) {
    case VtiType::float32: return "Float32";
    case VtiType::int8: return "Int8";
    case VtiType::uint8: return "UInt8";
  }
  return "";
}

std::size_t vti_type_size(VtiType t) { return t == VtiType::float32 ? 4 : 1; }

bool valid_array_name(const std::string& name) {
  if (name.empty()) return false;
  for (const char ch : name)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.')) return false;
  return true;
}

std::string format_g17(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

// The value of attribute `name` in the tag text `tag` (between '<' and '>'), or "" with found = false.
std::string attribute(const std::string& tag, const std::string& name, bool& found) {
  const std::string key = " " + name + "=\"";
  const auto a = tag.find(key);
  found = a != std::string::npos;
  if (!found) return "";
  const auto b = tag.find('"', a + key.size());
  if (b == std::string::npos) {
    found = false;
    return "";
  }
  return tag.substr(a + key.size(), b - a - key.size());
}

}  // namespace

const VtiField* VtiImage::field(const std::string& name) const {
  for (const auto& f : fields)
    if (f.name == name) return &f;
  return nullptr;
}

const VtiMetadata* VtiImage::meta(const std::string& name) const {
  for (const auto& m : metadata)
    if (m.name == name) return &m;
  return nullptr;
}

void write_vti(const std::filesystem::path& path, const Eigen::Vector2d& origin_m, const Eigen::Vector2d& spacing_m,
               int nx, int ny, const std::vector<VtiField>& point_fields, const std::vector<VtiMetadata>& metadata) {
  const std::string where = "vti '" + path.string() + "'";
  if (nx < 1 || ny < 1)
    throw InputError(where + " raster", std::to_string(nx) + " x " + std::to_string(ny), "expected at least 1 x 1 points");
  if (!(spacing_m.x() > 0 && spacing_m.y() > 0 && std::isfinite(spacing_m.x()) && std::isfinite(spacing_m.y()) &&
        origin_m.allFinite()))
    throw InputError(where + " spacing_m", format_g17(spacing_m.x()) + ", " + format_g17(spacing_m.y()),
                     "expected finite spacings > 0 and a finite origin");
  const std::size_t n = std::size_t(nx) * std::size_t(ny);
  std::string s;
  s += "<?xml version=\"1.0\"?>\n";
  s += "<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
  const std::string extent = "0 " + std::to_string(nx - 1) + " 0 " + std::to_string(ny - 1) + " 0 0";
  s += "<ImageData WholeExtent=\"" + extent + "\" Origin=\"" + format_g17(origin_m.x()) + " " +
       format_g17(origin_m.y()) + " 0\" Spacing=\"" + format_g17(spacing_m.x()) + " " + format_g17(spacing_m.y()) +
       " 1\">\n";
  if (!metadata.empty()) {
    s += "<FieldData>\n";
    for (const auto& m : metadata) {
      if (!valid_array_name(m.name) || m.values.empty())
        throw InputError(where + " metadata name", "\"" + m.name + "\"",
                         "expected a non-empty name of letters, digits, '_', '-', '.' and at least one value");
      s += "<DataArray type=\"Float64\" Name=\"" + m.name + "\" NumberOfTuples=\"" + std::to_string(m.values.size()) +
           "\" format=\"ascii\">\n";
      for (std::size_t k = 0; k < m.values.size(); ++k) {
        if (k) s += ' ';
        s += format_g17(m.values[k]);
      }
      s += "\n</DataArray>\n";
    }
    s += "</FieldData>\n";
  }
  // the first array is the one ParaView colours by and filters take by default
  s += "<Piece Extent=\"" + extent + "\">\n<PointData" +
       (point_fields.empty() ? std::string() : " Scalars=\"" + point_fields.front().name + "\"") + ">\n";
  std::string data;
  for (const auto& f : point_fields) {
    if (!valid_array_name(f.name))
      throw InputError(where + " field name", "\"" + f.name + "\"", "expected a name of letters, digits, '_', '-', '.'");
    if (f.values.size() != n)
      throw InputError(where + " field '" + f.name + "'", std::to_string(f.values.size()) + " values",
                       "expected one per point (" + std::to_string(n) + ")");
    s += "<DataArray type=\"" + std::string(vti_type_name(f.type)) + "\" Name=\"" + f.name +
         "\" format=\"appended\" offset=\"" + std::to_string(data.size()) + "\"/>\n";
    const std::uint64_t bytes = n * vti_type_size(f.type);
    data.append(reinterpret_cast<const char*>(&bytes), sizeof bytes);
    const std::size_t start = data.size();
    data.resize(start + bytes);
    char* out = data.data() + start;
    for (std::size_t k = 0; k < n; ++k) {
      const double v = f.values[k];
      if (f.type == VtiType::float32) {
        const float x = float(v);
        std::memcpy(out + 4 * k, &x, 4);
        continue;
      }
      const double lo = f.type == VtiType::int8 ? -128 : 0, hi = f.type == VtiType::int8 ? 127 : 255;
      if (!(v == std::floor(v) && v >= lo && v <= hi))
        throw InputError(where + " field '" + f.name + "'[" + std::to_string(k) + "]", format_g17(v),
                         std::string("expected an integer that ") + vti_type_name(f.type) + " holds");
      if (f.type == VtiType::int8) {
        const std::int8_t x = std::int8_t(v);
        std::memcpy(out + k, &x, 1);
      } else {
        out[k] = char(std::uint8_t(v));
      }
    }
  }
  s += "</PointData>\n</Piece>\n</ImageData>\n<AppendedData encoding=\"raw\">\n_";
  s += data;
  s += "\n</AppendedData>\n</VTKFile>\n";
  write_text_atomic(path, s);
}

VtiImage read_vti(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("cannot open '" + path.string() + "'");
  const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto fail = [&](const std::string& what) { return InputError(path.string() + ": " + what); };
  auto tag_at = [&](std::size_t pos) {
    const auto end = file.find('>', pos);
    if (end == std::string::npos) throw fail("truncated XML header");
    return file.substr(pos, end - pos);
  };
  auto attr = [&](const std::string& tag, const std::string& name) {
    bool found = false;
    std::string v = attribute(tag, name, found);
    if (!found) throw fail("<" + tag.substr(1, tag.find(' ') - 1) + "> has no " + name + " attribute");
    return v;
  };
  const auto vtk = file.find("<VTKFile");
  if (vtk == std::string::npos) throw fail("not a VTK XML file (no <VTKFile>)");
  const std::string head = tag_at(vtk);
  bool found = false;
  if (attribute(head, "type", found) != "ImageData") throw fail("expected a VTKFile of type \"ImageData\"");
  if (attribute(head, "byte_order", found) != "LittleEndian" || attribute(head, "header_type", found) != "UInt64")
    throw fail("expected byte_order=\"LittleEndian\" and header_type=\"UInt64\" (the files write_vti writes)");
  const auto appended = file.find("<AppendedData");
  const std::size_t xml_end = appended == std::string::npos ? file.size() : appended;
  const std::string xml = file.substr(0, xml_end);

  VtiImage img;
  const auto image = xml.find("<ImageData");
  if (image == std::string::npos) throw fail("no <ImageData> element");
  const std::string image_tag = tag_at(image);
  {
    std::istringstream e(attr(image_tag, "WholeExtent")), o(attr(image_tag, "Origin")), sp(attr(image_tag, "Spacing"));
    long ext[6];
    double org[3], spc[3];
    for (auto& v : ext) e >> v;
    for (auto& v : org) o >> v;
    for (auto& v : spc) sp >> v;
    if (!e || !o || !sp) throw fail("malformed WholeExtent, Origin or Spacing");
    if (ext[0] != 0 || ext[2] != 0 || ext[4] != 0 || ext[5] != 0 || ext[1] < 0 || ext[3] < 0 || ext[1] >= (1L << 30) ||
        ext[3] >= (1L << 30))
      throw fail("WholeExtent \"" + attr(image_tag, "WholeExtent") + "\": expected a 2D raster \"0 nx-1 0 ny-1 0 0\"");
    img.nx = int(ext[1] + 1);
    img.ny = int(ext[3] + 1);
    img.origin_m = {org[0], org[1]};
    img.spacing_m = {spc[0], spc[1]};
  }
  const std::size_t n = std::size_t(img.nx) * std::size_t(img.ny);

  // field data: ASCII Float64 arrays
  const auto fd = xml.find("<FieldData>"), fd_end = xml.find("</FieldData>");
  if (fd != std::string::npos) {
    if (fd_end == std::string::npos) throw fail("<FieldData> without its end");
    for (auto pos = xml.find("<DataArray", fd); pos != std::string::npos && pos < fd_end;
         pos = xml.find("<DataArray", pos + 1)) {
      const std::string tag = tag_at(pos);
      VtiMetadata m;
      m.name = attr(tag, "Name");
      if (attr(tag, "type") != "Float64" || attr(tag, "format") != "ascii")
        throw fail("field data '" + m.name + "': expected type=\"Float64\" format=\"ascii\"");
      const long count = std::atol(attr(tag, "NumberOfTuples").c_str());
      const auto body = xml.find('>', pos) + 1, body_end = xml.find("</DataArray>", body);
      if (body_end == std::string::npos) throw fail("field data '" + m.name + "' without </DataArray>");
      std::istringstream values(xml.substr(body, body_end - body));
      m.values.resize(std::size_t(std::max(count, 0L)));
      for (auto& v : m.values) values >> v;
      if (count < 1 || !values) throw fail("field data '" + m.name + "': expected " + attr(tag, "NumberOfTuples") + " numbers");
      img.metadata.push_back(std::move(m));
    }
  }

  // point data: raw appended arrays
  const auto pd = xml.find("<PointData"), pd_end = xml.find("</PointData>");
  if (pd == std::string::npos || pd_end == std::string::npos) throw fail("no <PointData> ... </PointData>");
  std::size_t base = std::string::npos;
  if (appended != std::string::npos) {
    const std::string tag = tag_at(appended);
    if (attr(tag, "encoding") != "raw") throw fail("expected <AppendedData encoding=\"raw\"> (the files write_vti writes)");
    const auto underscore = file.find('_', appended + tag.size());
    if (underscore == std::string::npos) throw fail("truncated: <AppendedData> has no data");
    base = underscore + 1;
  }
  for (auto pos = xml.find("<DataArray", pd); pos != std::string::npos && pos < pd_end;
       pos = xml.find("<DataArray", pos + 1)) {
    const std::string tag = tag_at(pos);
    VtiField f;
    f.name = attr(tag, "Name");
    const std::string type = attr(tag, "type");
    if (type == "Float32") f.type = VtiType::float32;
    else if (type == "Int8") f.type = VtiType::int8;
    else if (type == "UInt8") f.type = VtiType::uint8;
    else throw fail("point array '" + f.name + "' of type \"" + type + "\": expected Float32, Int8 or UInt8");
    bool has_components = false;
    const std::string components = attribute(tag, "NumberOfComponents", has_components);
    if (has_components && components != "1") throw fail("point array '" + f.name + "': expected one component");
    if (attr(tag, "format") != "appended")
      throw fail("point array '" + f.name + "' in format \"" + attr(tag, "format") + "\": expected \"appended\"");
    if (base == std::string::npos) throw fail("truncated: no <AppendedData> for point array '" + f.name + "'");
    const std::size_t offset = std::size_t(std::atoll(attr(tag, "offset").c_str()));
    const std::size_t bytes = n * vti_type_size(f.type);
    const std::size_t at = base + offset;
    if (at + 8 > file.size() || at + 8 + bytes > file.size())
      throw fail("truncated: point array '" + f.name + "' needs " + std::to_string(8 + bytes) + " bytes at byte " +
                 std::to_string(at) + ", the file has " + std::to_string(file.size()));
    std::uint64_t header = 0;
    std::memcpy(&header, file.data() + at, 8);
    if (header != bytes)
      throw fail("point array '" + f.name + "' holds " + std::to_string(header) + " bytes: expected " +
                 std::to_string(bytes) + " (" + std::to_string(n) + " points of " + type + ")");
    f.values.resize(n);
    const char* src = file.data() + at + 8;
    for (std::size_t k = 0; k < n; ++k) {
      if (f.type == VtiType::float32) {
        float x;
        std::memcpy(&x, src + 4 * k, 4);
        f.values[k] = x;
      } else if (f.type == VtiType::int8) {
        f.values[k] = double(std::int8_t(src[k]));
      } else {
        f.values[k] = double(std::uint8_t(src[k]));
      }
    }
    img.fields.push_back(std::move(f));
  }
  return img;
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
