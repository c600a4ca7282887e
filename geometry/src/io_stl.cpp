// STL, ASCII and binary. STL stores every triangle with its own three coordinates, so
// the reader welds points that are exactly equal (bit for bit, with -0 == +0).
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <unordered_map>

#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/io.h"
#include "file_writer.h"
#include "io_common.h"
#include "text_reader.h"

namespace crackmesh::geometry {
namespace {

using io_detail::TextReader;

struct PointKey {
  double x, y, z;
  bool operator==(const PointKey& o) const { return x == o.x && y == o.y && z == o.z; }
};

struct PointKeyHash {
  std::size_t operator()(const PointKey& k) const {
    auto bits = [](double v) {
      std::uint64_t b;
      v = (v == 0.0) ? 0.0 : v;  // -0 and +0 weld
      std::memcpy(&b, &v, sizeof b);
      return b;
    };
    std::uint64_t h = bits(k.x) * 0x9E3779B97F4A7C15ull;
    h ^= bits(k.y) + 0x632BE59BD9B4E019ull + (h << 6) + (h >> 2);
    h ^= bits(k.z) + 0x85EBCA77C2B2AE63ull + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h);
  }
};

class Welder {
 public:
  explicit Welder(SurfaceMesh& mesh) : mesh_(mesh) {}
  Index add(const Vec3& p) {
    const auto [it, inserted] = ids_.try_emplace(PointKey{p.x, p.y, p.z}, mesh_.nb_points());
    if (inserted) mesh_.points.push_back(p);
    return it->second;
  }

 private:
  SurfaceMesh& mesh_;
  std::unordered_map<PointKey, Index, PointKeyHash> ids_;
};

bool starts_with_solid(const std::string& data) {
  std::size_t i = 0;
  while (i < data.size() && std::isspace(static_cast<unsigned char>(data[i]))) ++i;
  return data.compare(i, 5, "solid") == 0;
}

void expect_keyword(TextReader& in, std::string_view keyword) {
  const std::string_view t = in.expect("\"" + std::string(keyword) + "\"");
  if (t != keyword) in.fail("expected \"" + std::string(keyword) + "\", got " + io_detail::quoted(t));
}

SurfaceMesh read_ascii_stl(const std::filesystem::path& path, std::string data) {
  SurfaceMesh mesh;
  Welder welder(mesh);
  io_detail::LabelIds labels("patch");
  TextReader in(path, std::move(data), '\0');
  while (!in.at_end()) {
    expect_keyword(in, "solid");
    const std::string name(in.rest_of_line());
    const Index patch = labels.id_of(name, mesh.patch_names);
    for (;;) {
      const std::string_view t = in.expect("\"facet\" or \"endsolid\"");
      if (t == "endsolid") {
        in.rest_of_line();
        break;
      }
      if (t != "facet") in.fail("expected \"facet\" or \"endsolid\", got " + io_detail::quoted(t));
      const std::string facet = "facet " + std::to_string(mesh.triangles.size());
      expect_keyword(in, "normal");
      for (int k = 0; k < 3; ++k) in.expect_double(facet + " normal");
      expect_keyword(in, "outer");
      expect_keyword(in, "loop");
      Triangle tri;
      for (int k = 0; k < 3; ++k) {
        expect_keyword(in, "vertex");
        tri[k] = welder.add(in.expect_point(facet + " vertex " + std::to_string(k)));
      }
      expect_keyword(in, "endloop");
      expect_keyword(in, "endfacet");
      mesh.triangles.push_back(tri);
      mesh.patch.push_back(patch);
    }
  }
  io_detail::check_indices(path.string(), mesh.nb_points(), mesh.triangles);
  return mesh;
}

SurfaceMesh read_binary_stl(const std::filesystem::path& path, const std::string& data) {
  const std::string p = path.string();
  if (data.size() < 84)
    throw Error(ErrorCode::FileFormat,
                p + ": truncated binary STL: " + std::to_string(data.size()) + " bytes, the header alone needs 84");
  std::uint32_t count;
  std::memcpy(&count, data.data() + 80, 4);
  const std::uint64_t expected = 84ull + 50ull * count;
  if (data.size() < expected)
    throw Error(ErrorCode::FileFormat, p + ": truncated binary STL: the header declares " + std::to_string(count) +
                                           " triangles (" + std::to_string(expected) + " bytes) but the file has " +
                                           std::to_string(data.size()) + " bytes; triangle record " +
                                           std::to_string((data.size() - 84) / 50) + " is incomplete");
  if (data.size() > expected)
    throw Error(ErrorCode::FileFormat, p + ": binary STL declares " + std::to_string(count) + " triangles (" +
                                           std::to_string(expected) + " bytes) but the file has " +
                                           std::to_string(data.size()) + " bytes");
  SurfaceMesh mesh;
  Welder welder(mesh);
  mesh.triangles.reserve(count);
  mesh.patch.reserve(count);
  for (std::uint32_t t = 0; t < count; ++t) {
    const char* rec = data.data() + 84 + 50ull * t;
    float v[12];
    std::memcpy(v, rec, sizeof v);
    std::uint16_t attribute;
    std::memcpy(&attribute, rec + 48, 2);
    Triangle tri;
    for (int k = 0; k < 3; ++k) {
      const Vec3 q{v[3 + 3 * k], v[4 + 3 * k], v[5 + 3 * k]};
      if (!is_finite(q))
        throw Error(ErrorCode::FileFormat, p + ": triangle record " + std::to_string(t) + " vertex " +
                                               std::to_string(k) + " has a non-finite coordinate");
      tri[k] = welder.add(q);
    }
    mesh.triangles.push_back(tri);
    mesh.patch.push_back(attribute);
  }
  io_detail::check_indices(p, mesh.nb_points(), mesh.triangles);
  return mesh;
}

Vec3 unit_normal(const SurfaceMesh& mesh, const Triangle& t) {
  const auto& P = mesh.points;
  return normalized(cross(P[t[1]] - P[t[0]], P[t[2]] - P[t[0]]));
}

}  // namespace

SurfaceMesh read_stl(const std::filesystem::path& path) {
  std::string data = io_detail::read_file(path);
  if (data.empty()) throw Error(ErrorCode::FileFormat, path.string() + ": empty file");
  if (data.size() >= 84) {
    std::uint32_t count;
    std::memcpy(&count, data.data() + 80, 4);
    if (data.size() == 84ull + 50ull * count) return read_binary_stl(path, data);
  }
  if (starts_with_solid(data)) return read_ascii_stl(path, std::move(data));
  return read_binary_stl(path, data);
}

void write_stl(const SurfaceMesh& mesh, const std::filesystem::path& path, StlEncoding encoding) {
  const auto& P = mesh.points;
  auto patch_of = [&](std::size_t t) { return mesh.patch.empty() ? 0 : mesh.patch[t]; };
  if (encoding == StlEncoding::Binary) {
    io_detail::FileWriter out(path, true);
    char header[80] = {};
    std::snprintf(header, sizeof header, "crackmesh binary STL, patch id in the attribute field");
    out.write_bytes(header, 80);
    const std::uint32_t count = static_cast<std::uint32_t>(mesh.triangles.size());
    out.write_bytes(&count, 4);
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      const Triangle& tri = mesh.triangles[t];
      const Vec3 n = unit_normal(mesh, tri);
      float v[12] = {float(n.x), float(n.y), float(n.z)};
      for (int k = 0; k < 3; ++k) {
        v[3 + 3 * k] = float(P[tri[k]].x);
        v[4 + 3 * k] = float(P[tri[k]].y);
        v[5 + 3 * k] = float(P[tri[k]].z);
      }
      out.write_bytes(v, sizeof v);
      if (patch_of(t) < 0 || patch_of(t) > 65535)
        throw Error(ErrorCode::InvalidArgument, path.string() + ": triangle " + std::to_string(t) + " has patch " +
                                                    std::to_string(patch_of(t)) +
                                                    ", which binary STL cannot store (0 to 65535)");
      const std::uint16_t attribute = static_cast<std::uint16_t>(patch_of(t));
      out.write_bytes(&attribute, 2);
    }
    out.commit();
    return;
  }
  io_detail::FileWriter out(path);
  std::size_t t = 0;
  while (t < mesh.triangles.size()) {
    const Index patch = patch_of(t);
    const std::string name = "patch_" + std::to_string(patch);
    out << "solid " << name << '\n';
    for (; t < mesh.triangles.size() && patch_of(t) == patch; ++t) {
      const Triangle& tri = mesh.triangles[t];
      const Vec3 n = unit_normal(mesh, tri);
      out << "facet normal " << n.x << ' ' << n.y << ' ' << n.z << "\n outer loop\n";
      for (int k = 0; k < 3; ++k) out << "  vertex " << P[tri[k]].x << ' ' << P[tri[k]].y << ' ' << P[tri[k]].z << '\n';
      out << " endloop\nendfacet\n";
    }
    out << "endsolid " << name << '\n';
  }
  out.commit();
}

}  // namespace crackmesh::geometry
