// VTK XML UnstructuredGrid (.vtu). Written with inline base64 binary data arrays
// (header_type UInt64, little endian, uncompressed); read in that form or ASCII.
// Tets (VTK type 10) come first, then the boundary triangles (type 5). Cell data:
// region (tets; -1 on triangles), patch (triangles; -1 on tets), alpha, gamma and
// min_dihedral (tets; 0 on triangles), and with crack fronts `front` (point and cell data:
// the front's index + 1 on its points and the tets touching it, 0 elsewhere).
#include <algorithm>
#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <pugixml.hpp>

#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/io.h"
#include "crackmesh/geometry/quality.h"
#include "file_writer.h"
#include "io_common.h"
#include "text_reader.h"

namespace crackmesh::geometry {
namespace {

static_assert(std::endian::native == std::endian::little, "the VTU writer assumes a little-endian machine");

constexpr char BASE64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

void append_base64(std::string& out, const unsigned char* data, std::size_t n) {
  std::size_t i = 0;
  for (; i + 2 < n; i += 3) {
    const unsigned v = (data[i] << 16) | (data[i + 1] << 8) | data[i + 2];
    out += BASE64[(v >> 18) & 63];
    out += BASE64[(v >> 12) & 63];
    out += BASE64[(v >> 6) & 63];
    out += BASE64[v & 63];
  }
  if (i < n) {
    unsigned v = data[i] << 16;
    if (i + 1 < n) v |= data[i + 1] << 8;
    out += BASE64[(v >> 18) & 63];
    out += BASE64[(v >> 12) & 63];
    out += (i + 1 < n) ? BASE64[(v >> 6) & 63] : '=';
    out += '=';
  }
}

// Decodes base64, ignoring white space; false on an invalid character.
bool decode_base64(std::string_view in, std::string& out) {
  unsigned buffer = 0;
  int bits = 0;
  for (char ch : in) {
    int v;
    if (ch >= 'A' && ch <= 'Z')
      v = ch - 'A';
    else if (ch >= 'a' && ch <= 'z')
      v = ch - 'a' + 26;
    else if (ch >= '0' && ch <= '9')
      v = ch - '0' + 52;
    else if (ch == '+')
      v = 62;
    else if (ch == '/')
      v = 63;
    else if (ch == '=' || ch == ' ' || ch == '\n' || ch == '\r' || ch == '\t')
      continue;
    else
      return false;
    buffer = (buffer << 6) | v;
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>((buffer >> bits) & 0xFF);
    }
  }
  return true;
}

template <class T>
void write_array(io_detail::FileWriter& out, const char* type, const char* name, int components,
                 const std::vector<T>& v) {
  out << "        <DataArray type=\"" << type << "\" Name=\"" << name << "\"";
  if (components > 1) out << " NumberOfComponents=\"" << components << "\"";
  out << " format=\"binary\">\n          ";
  std::vector<unsigned char> bytes(8 + v.size() * sizeof(T));
  const std::uint64_t nbytes = v.size() * sizeof(T);
  std::memcpy(bytes.data(), &nbytes, 8);
  if (!v.empty()) std::memcpy(bytes.data() + 8, v.data(), nbytes);
  std::string encoded;
  encoded.reserve(bytes.size() * 4 / 3 + 4);
  append_base64(encoded, bytes.data(), bytes.size());
  out << encoded << "\n        </DataArray>\n";
}

struct VtuContext {
  std::string path;
  bool header64;
};

[[noreturn]] void fail(const VtuContext& c, const std::string& what) {
  throw Error(ErrorCode::FileFormat, c.path + ": " + what);
}

// Reads a DataArray as doubles (integers up to 2^53 are exact).
std::vector<double> read_array(const VtuContext& c, const pugi::xml_node& node, std::size_t expected) {
  const std::string name = node.attribute("Name").as_string("(unnamed)");
  const std::string type = node.attribute("type").as_string();
  const std::string format = node.attribute("format").as_string("ascii");
  const int components = node.attribute("NumberOfComponents").as_int(1);
  const std::size_t count = expected == SIZE_MAX ? SIZE_MAX : expected * components;
  std::vector<double> values;
  if (format == "ascii") {
    const std::string_view text = node.child_value();
    std::size_t i = 0;
    while (i < text.size()) {
      while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
      if (i >= text.size()) break;
      std::size_t j = i;
      while (j < text.size() && !std::isspace(static_cast<unsigned char>(text[j]))) ++j;
      double v;
      const auto [ptr, ec] = std::from_chars(text.data() + i, text.data() + j, v);
      if (ec != std::errc() || ptr != text.data() + j)
        fail(c, "DataArray \"" + name + "\": expected a number, got " + io_detail::quoted(text.substr(i, j - i)));
      values.push_back(v);
      i = j;
    }
  } else if (format == "binary") {
    std::string raw;
    if (!decode_base64(node.child_value(), raw)) fail(c, "DataArray \"" + name + "\": invalid base64 data");
    const std::size_t header = c.header64 ? 8 : 4;
    if (raw.size() < header) fail(c, "DataArray \"" + name + "\": truncated binary data");
    std::uint64_t nbytes = 0;
    std::memcpy(&nbytes, raw.data(), header);
    if (raw.size() < header + nbytes) fail(c, "DataArray \"" + name + "\": truncated binary data");
    const char* d = raw.data() + header;
    auto convert = [&](auto tag) {
      using T = decltype(tag);
      const std::size_t n = nbytes / sizeof(T);
      values.resize(n);
      for (std::size_t k = 0; k < n; ++k) {
        T v;
        std::memcpy(&v, d + k * sizeof(T), sizeof(T));
        values[k] = static_cast<double>(v);
      }
    };
    if (type == "Float64")
      convert(double{});
    else if (type == "Float32")
      convert(float{});
    else if (type == "Int64")
      convert(std::int64_t{});
    else if (type == "Int32")
      convert(std::int32_t{});
    else if (type == "UInt64")
      convert(std::uint64_t{});
    else if (type == "UInt32")
      convert(std::uint32_t{});
    else if (type == "Int8")
      convert(std::int8_t{});
    else if (type == "UInt8")
      convert(std::uint8_t{});
    else
      fail(c, "DataArray \"" + name + "\": unsupported type " + type);
  } else {
    throw Error(ErrorCode::UnsupportedFormat, c.path + ": DataArray \"" + name + "\" uses format \"" + format +
                                                  "\"; only ascii and binary are supported");
  }
  if (count != SIZE_MAX && values.size() != count)
    fail(c, "DataArray \"" + name + "\" has " + std::to_string(values.size()) + " values, expected " +
                std::to_string(count));
  return values;
}

}  // namespace

void write_vtu(const TetMesh& mesh, const std::filesystem::path& path) {
  const std::size_t nt = mesh.tets.size(), nb = mesh.boundary.size(), nc = nt + nb;
  std::vector<double> coords;
  coords.reserve(mesh.points.size() * 3);
  for (const Vec3& p : mesh.points) coords.insert(coords.end(), {p.x, p.y, p.z});
  std::vector<std::int64_t> connectivity, offsets;
  std::vector<std::uint8_t> types;
  connectivity.reserve(nt * 4 + nb * 3);
  offsets.reserve(nc);
  types.reserve(nc);
  std::vector<std::int32_t> region(nc, -1), patch(nc, -1);
  std::vector<double> alpha(nc, 0.0), gamma(nc, 0.0), min_dihedral(nc, 0.0);
  const bool quadratic = mesh.quadratic();
  for (std::size_t t = 0; t < nt; ++t) {
    const Tet& k = mesh.tets[t];
    connectivity.insert(connectivity.end(), k.begin(), k.end());
    if (quadratic)  // VTK_QUADRATIC_TETRA: edges 0-1, 1-2, 2-0, 0-3, 1-3, 2-3
      for (int e : TET10_EDGE_ORDER) connectivity.push_back(mesh.edge_points[t][e]);
    offsets.push_back(static_cast<std::int64_t>(connectivity.size()));
    types.push_back(quadratic ? 24 : 10);
    region[t] = mesh.region.empty() ? 0 : mesh.region[t];
    const auto& P = mesh.points;
    const TetQuality q = tet_quality(P[k[0]], P[k[1]], P[k[2]], P[k[3]]);
    alpha[t] = q.alpha;
    gamma[t] = q.gamma;
    min_dihedral[t] = q.min_dihedral;
  }
  for (std::size_t t = 0; t < nb; ++t) {
    const Triangle& f = mesh.boundary[t];
    connectivity.insert(connectivity.end(), f.begin(), f.end());
    if (quadratic)  // VTK_QUADRATIC_TRIANGLE: edges 0-1, 1-2, 2-0
      connectivity.insert(connectivity.end(), mesh.boundary_edge_points[t].begin(), mesh.boundary_edge_points[t].end());
    offsets.push_back(static_cast<std::int64_t>(connectivity.size()));
    types.push_back(quadratic ? 22 : 5);
    patch[nt + t] = mesh.boundary_patch.empty() ? 0 : mesh.boundary_patch[t];
  }
  io_detail::FileWriter out(path);
  out << "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
         "  <UnstructuredGrid>\n"
      << "    <Piece NumberOfPoints=\"" << mesh.points.size() << "\" NumberOfCells=\"" << nc << "\">\n"
      << "      <Points>\n";
  write_array(out, "Float64", "Points", 3, coords);
  out << "      </Points>\n      <Cells>\n";
  write_array(out, "Int64", "connectivity", 1, connectivity);
  write_array(out, "Int64", "offsets", 1, offsets);
  write_array(out, "UInt8", "types", 1, types);
  // Crack fronts (TetMesh::lines): point data `front` (the line's index + 1 on its points,
  // 0 elsewhere) and cell data `front` (the same on the tets touching it).
  std::vector<std::int32_t> front_point, front_cell;
  if (!mesh.lines.empty()) {
    front_point.assign(mesh.points.size(), 0);
    front_cell.assign(nc, 0);
    for (std::size_t l = 0; l < mesh.lines.size(); ++l)
      for (Index v : mesh.lines[l].points)
        if (front_point[v] == 0) front_point[v] = static_cast<std::int32_t>(l + 1);
    for (std::size_t t = 0; t < nt; ++t)
      for (Index v : mesh.tets[t])
        if (front_point[v] != 0) front_cell[t] = front_point[v];
  }
  out << "      </Cells>\n";
  if (!mesh.lines.empty()) {
    out << "      <PointData>\n";
    write_array(out, "Int32", "front", 1, front_point);
    out << "      </PointData>\n";
  }
  out << "      <CellData Scalars=\"region\">\n";
  write_array(out, "Int32", "region", 1, region);
  write_array(out, "Int32", "patch", 1, patch);
  write_array(out, "Float64", "alpha", 1, alpha);
  write_array(out, "Float64", "gamma", 1, gamma);
  write_array(out, "Float64", "min_dihedral", 1, min_dihedral);
  if (!mesh.lines.empty()) write_array(out, "Int32", "front", 1, front_cell);
  out << "      </CellData>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  out.commit();
}

TetMesh read_vtu(const std::filesystem::path& path) {
  const std::string text = io_detail::read_file(path);
  if (text.empty()) throw Error(ErrorCode::FileFormat, path.string() + ": empty file");
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed = doc.load_buffer(text.data(), text.size());
  VtuContext c{path.string(), false};
  if (!parsed) {
    const std::size_t offset = static_cast<std::size_t>(parsed.offset);
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + std::min(offset, text.size()), '\n'));
    throw Error(ErrorCode::FileFormat, c.path + ":" + std::to_string(line) + ": XML error: " + parsed.description());
  }
  const pugi::xml_node root = doc.child("VTKFile");
  if (!root || std::string(root.attribute("type").as_string()) != "UnstructuredGrid")
    fail(c, "not a VTK UnstructuredGrid file");
  if (root.attribute("compressor"))
    throw Error(ErrorCode::UnsupportedFormat, c.path + ": compressed data arrays are not supported");
  if (std::string(root.attribute("byte_order").as_string("LittleEndian")) != "LittleEndian")
    throw Error(ErrorCode::UnsupportedFormat, c.path + ": big-endian data is not supported");
  c.header64 = std::string(root.attribute("header_type").as_string("UInt32")) == "UInt64";
  const pugi::xml_node piece = root.child("UnstructuredGrid").child("Piece");
  if (!piece) fail(c, "no <Piece> element");
  if (piece.next_sibling("Piece"))
    throw Error(ErrorCode::UnsupportedFormat, c.path + ": several pieces are not supported");
  const long long np = piece.attribute("NumberOfPoints").as_llong(-1);
  const long long nc = piece.attribute("NumberOfCells").as_llong(-1);
  if (np < 0 || nc < 0) fail(c, "<Piece> lacks NumberOfPoints or NumberOfCells");

  auto find_array = [&](const pugi::xml_node& parent, const char* name) {
    for (pugi::xml_node a : parent.children("DataArray"))
      if (std::string(a.attribute("Name").as_string()) == name) return a;
    return pugi::xml_node();
  };
  const pugi::xml_node points_node = piece.child("Points").child("DataArray");
  if (!points_node) fail(c, "no <Points> data");
  if (points_node.attribute("NumberOfComponents").as_int(1) != 3) fail(c, "points must have 3 components");
  const std::vector<double> coords = read_array(c, points_node, np);
  const pugi::xml_node cells = piece.child("Cells");
  const pugi::xml_node conn_node = find_array(cells, "connectivity");
  const pugi::xml_node off_node = find_array(cells, "offsets");
  const pugi::xml_node type_node = find_array(cells, "types");
  if (!conn_node || !off_node || !type_node) fail(c, "<Cells> needs connectivity, offsets and types");
  const std::vector<double> offsets = read_array(c, off_node, nc);
  const std::vector<double> types = read_array(c, type_node, nc);
  const std::vector<double> conn = read_array(c, conn_node, SIZE_MAX);
  const pugi::xml_node cell_data = piece.child("CellData");
  std::vector<double> region, patch;
  if (const auto n = find_array(cell_data, "region")) region = read_array(c, n, nc);
  if (const auto n = find_array(cell_data, "patch")) patch = read_array(c, n, nc);

  TetMesh mesh;
  mesh.points.resize(np);
  for (long long v = 0; v < np; ++v) {
    mesh.points[v] = {coords[3 * v], coords[3 * v + 1], coords[3 * v + 2]};
    if (!is_finite(mesh.points[v])) fail(c, "point " + std::to_string(v) + " has a non-finite coordinate");
  }
  double start = 0;
  for (long long k = 0; k < nc; ++k) {
    const double end = offsets[k];
    const int type = static_cast<int>(types[k]);
    const int n = static_cast<int>(end - start);
    if (end < start || end > static_cast<double>(conn.size()))
      fail(c, "cell " + std::to_string(k) + " has an invalid offset " + std::to_string(end));
    std::array<Index, 10> ids{};
    if (type == 10 || type == 5 || type == 24 || type == 22) {
      const int expected = type == 10 ? 4 : (type == 5 ? 3 : (type == 24 ? 10 : 6));
      if (n != expected)
        fail(c, "cell " + std::to_string(k) + " of type " + std::to_string(type) + " has " + std::to_string(n) +
                    " points");
      for (int j = 0; j < n; ++j) {
        const double v = conn[static_cast<std::size_t>(start) + j];
        if (v < 0 || v >= static_cast<double>(np))
          fail(c, "cell " + std::to_string(k) + " uses point " + std::to_string(static_cast<long long>(v)) +
                      ", out of range [0, " + std::to_string(np - 1) + "]");
        ids[j] = static_cast<Index>(v);
      }
    } else if (type != 1 && type != 3) {
      throw Error(ErrorCode::UnsupportedFormat, c.path + ": cell " + std::to_string(k) + " has VTK type " +
                                                    std::to_string(type) +
                                                    "; only (quadratic) tets and triangles are supported");
    }
    if (type == 10 || type == 24) {
      mesh.tets.push_back({ids[0], ids[1], ids[2], ids[3]});
      mesh.region.push_back(region.empty() ? 0 : static_cast<Index>(region[k]));
      if (type == 24) {
        std::array<Index, 6> e;
        for (int j = 0; j < 6; ++j) e[TET10_EDGE_ORDER[j]] = ids[4 + j];
        mesh.edge_points.push_back(e);
      }
    } else if (type == 5 || type == 22) {
      mesh.boundary.push_back({ids[0], ids[1], ids[2]});
      mesh.boundary_patch.push_back(patch.empty() ? 0 : static_cast<Index>(patch[k]));
      if (type == 22) mesh.boundary_edge_points.push_back({ids[3], ids[4], ids[5]});
    }
    start = end;
  }
  if (mesh.tets.empty()) fail(c, "contains no tetrahedra");
  if ((!mesh.edge_points.empty() && mesh.edge_points.size() != mesh.tets.size()) ||
      (mesh.quadratic() && mesh.boundary_edge_points.size() != mesh.boundary.size()))
    fail(c, "mixes linear and quadratic cells");
  return mesh;
}

}  // namespace crackmesh::geometry
