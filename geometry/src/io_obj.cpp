// Wavefront OBJ: `v`, `f` (with v/vt/vn forms and negative indices) and `g`/`o` groups.
// Patches are written as `g patch_<id> [name]`.
#include <charconv>
#include <vector>

#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/io.h"
#include "file_writer.h"
#include "io_common.h"
#include "text_reader.h"

namespace crackmesh::geometry {
namespace {

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

}  // namespace

SurfaceMesh read_obj(const std::filesystem::path& path) {
  const std::string p = path.string();
  const std::string data = io_detail::read_file(path);
  if (data.empty()) throw Error(ErrorCode::FileFormat, p + ": empty file");
  SurfaceMesh mesh;
  io_detail::LabelIds labels("patch");
  Index patch = 0;
  int line_no = 0;
  auto fail = [&](const std::string& what) {
    throw Error(ErrorCode::FileFormat, p + ":" + std::to_string(line_no) + ": " + what);
  };
  std::size_t pos = 0;
  while (pos < data.size()) {
    std::size_t end = data.find('\n', pos);
    if (end == std::string::npos) end = data.size();
    std::string_view line(data.data() + pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (const auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    const auto tokens = split(line);
    if (tokens.empty()) continue;
    const std::string_view key = tokens[0];
    if (key == "v") {
      if (tokens.size() < 4) fail("vertex needs three coordinates");
      double c[3];
      for (int k = 0; k < 3; ++k) {
        std::string_view t = tokens[1 + k];
        if (!t.empty() && t.front() == '+') t.remove_prefix(1);
        const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), c[k]);
        if (ec != std::errc() || ptr != t.data() + t.size())
          fail("expected a number for vertex " + std::to_string(mesh.points.size()) + " coordinate " +
               std::to_string(k) + ", got " + io_detail::quoted(tokens[1 + k]));
        if (!std::isfinite(c[k])) fail("vertex " + std::to_string(mesh.points.size()) + " has a non-finite coordinate");
      }
      mesh.points.push_back({c[0], c[1], c[2]});
    } else if (key == "f") {
      if (tokens.size() != 4)
        fail("face has " + std::to_string(tokens.size() - 1) + " vertices; only triangles are supported");
      Triangle tri;
      for (int k = 0; k < 3; ++k) {
        const std::string_view t = tokens[1 + k].substr(0, tokens[1 + k].find('/'));
        long long v = 0;
        const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
        if (ec != std::errc() || ptr != t.data() + t.size() || v == 0)
          fail("expected a vertex index, got " + io_detail::quoted(tokens[1 + k]));
        const long long n = static_cast<long long>(mesh.points.size());
        const long long id = v > 0 ? v - 1 : n + v;
        if (id < 0 || id >= n)
          fail("vertex index " + std::to_string(v) + " out of range (" + std::to_string(n) + " vertices so far)");
        tri[k] = static_cast<Index>(id);
      }
      mesh.triangles.push_back(tri);
      mesh.patch.push_back(patch);
    } else if (key == "g" || key == "o") {
      if (tokens.size() >= 2) {
        patch = labels.id_of(std::string(tokens[1]), mesh.patch_names);
        if (tokens.size() >= 3 && io_detail::parse_label(tokens[1], "patch")) {
          std::string name(tokens[2]);
          for (std::size_t k = 3; k < tokens.size(); ++k) name += " " + std::string(tokens[k]);
          mesh.patch_names[patch] = name;
        }
      }
    }
    // vt, vn, vp, s, usemtl, mtllib, l, ...: not geometry we use.
  }
  io_detail::check_indices(p, mesh.nb_points(), mesh.triangles);
  return mesh;
}

void write_obj(const SurfaceMesh& mesh, const std::filesystem::path& path) {
  io_detail::FileWriter out(path);
  out << "# crackmesh surface: " << mesh.points.size() << " points, " << mesh.triangles.size() << " triangles\n";
  for (const Vec3& p : mesh.points) out << "v " << p.x << ' ' << p.y << ' ' << p.z << '\n';
  Index current = NO_INDEX;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Index patch = mesh.patch.empty() ? 0 : mesh.patch[t];
    if (patch != current) {
      out << "g patch_" << patch;
      if (const auto it = mesh.patch_names.find(patch); it != mesh.patch_names.end()) out << ' ' << it->second;
      out << '\n';
      current = patch;
    }
    const Triangle& tri = mesh.triangles[t];
    out << "f " << tri[0] + 1 << ' ' << tri[1] + 1 << ' ' << tri[2] + 1 << '\n';
  }
  out.commit();
}

}  // namespace crackmesh::geometry
