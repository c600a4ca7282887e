// Medit .mesh (ASCII): Vertices, Triangles (ref = patch), Tetrahedra (ref = region).
// Other sections of known record size are read and dropped.
#include <map>

#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/io.h"
#include "file_writer.h"
#include "io_common.h"
#include "text_reader.h"

namespace crackmesh::geometry {
namespace {

struct MeditData {
  std::vector<Vec3> points;
  std::vector<Triangle> triangles;
  std::vector<Index> triangle_refs;
  std::vector<Tet> tets;
  std::vector<Index> tet_refs;
};

// Integers per record of the sections we skip.
const std::map<std::string_view, int>& skipped_sections() {
  static const std::map<std::string_view, int> sizes = {{"Edges", 3},
                                                        {"Corners", 1},
                                                        {"RequiredVertices", 1},
                                                        {"Ridges", 1},
                                                        {"RequiredEdges", 1},
                                                        {"RequiredTriangles", 1},
                                                        {"Quadrilaterals", 5},
                                                        {"Hexahedra", 9},
                                                        {"Prisms", 7},
                                                        {"Normals", 3},
                                                        {"NormalAtVertices", 2},
                                                        {"Tangents", 3},
                                                        {"TangentAtVertices", 2},
                                                        {"RequiredTetrahedra", 1}};
  return sizes;
}

MeditData read_medit(const std::filesystem::path& path) {
  std::string text = io_detail::read_file(path);
  if (text.empty()) throw Error(ErrorCode::FileFormat, path.string() + ": empty file");
  io_detail::TextReader in(path, std::move(text), '#');
  MeditData d;
  bool have_version = false;
  std::int64_t nv = -1;
  for (;;) {
    const std::string_view key = in.next();
    if (key.empty() || key == "End") break;
    if (key == "MeshVersionFormatted") {
      in.expect_int_in("the mesh version", 1, 4);
      have_version = true;
    } else if (key == "Dimension") {
      if (in.expect_int("the dimension") != 3) in.fail("only Dimension 3 is supported");
    } else if (key == "Vertices") {
      nv = in.expect_int_in("the vertex count", 0, INT32_MAX);
      d.points.reserve(in.room_for(nv, 8));  // "0 0 0 0\n"
      for (std::int64_t v = 0; v < nv; ++v) {
        const std::string what = "vertex " + std::to_string(v + 1) + " of " + std::to_string(nv);
        d.points.push_back(in.expect_point(what));
        in.expect_int(what + " reference");
      }
    } else if (key == "Triangles" || key == "Tetrahedra") {
      if (nv < 0) in.fail(std::string(key) + " before Vertices");
      const bool tet = (key == "Tetrahedra");
      const int k = tet ? 4 : 3;
      const std::int64_t n = in.expect_int_in("the " + std::string(key) + " count", 0, INT32_MAX);
      for (std::int64_t e = 0; e < n; ++e) {
        const std::string what =
            std::string(tet ? "tetrahedron " : "triangle ") + std::to_string(e + 1) + " of " + std::to_string(n);
        std::array<Index, 4> ids{};
        for (int j = 0; j < k; ++j) ids[j] = static_cast<Index>(in.expect_int_in(what + " vertex", 1, nv) - 1);
        const Index ref = static_cast<Index>(in.expect_int_in(what + " reference", 0, INT32_MAX));
        if (tet) {
          d.tets.push_back(ids);
          d.tet_refs.push_back(ref);
        } else {
          d.triangles.push_back({ids[0], ids[1], ids[2]});
          d.triangle_refs.push_back(ref);
        }
      }
    } else if (const auto it = skipped_sections().find(key); it != skipped_sections().end()) {
      const std::int64_t n = in.expect_int_in("the " + std::string(key) + " count", 0, INT32_MAX);
      for (std::int64_t e = 0; e < n * it->second; ++e) in.expect_double(std::string(key) + " entry");
    } else {
      in.fail("unsupported section " + io_detail::quoted(key));
    }
  }
  if (!have_version) throw Error(ErrorCode::FileFormat, path.string() + ": missing MeshVersionFormatted");
  if (nv < 0) throw Error(ErrorCode::FileFormat, path.string() + ": no Vertices section");
  return d;
}

void write_medit(const std::filesystem::path& path, const std::vector<Vec3>& points,
                 const std::vector<Triangle>& triangles, const std::vector<Index>& patch, const std::vector<Tet>* tets,
                 const std::vector<Index>* region) {
  io_detail::FileWriter out(path);
  out << "MeshVersionFormatted 2\n\nDimension 3\n\nVertices\n" << points.size() << '\n';
  for (const Vec3& p : points) out << p.x << ' ' << p.y << ' ' << p.z << " 0\n";
  out << "\nTriangles\n" << triangles.size() << '\n';
  for (std::size_t t = 0; t < triangles.size(); ++t)
    out << triangles[t][0] + 1 << ' ' << triangles[t][1] + 1 << ' ' << triangles[t][2] + 1 << ' '
        << (patch.empty() ? 0 : patch[t]) << '\n';
  if (tets) {
    out << "\nTetrahedra\n" << tets->size() << '\n';
    for (std::size_t t = 0; t < tets->size(); ++t) {
      const Tet& e = (*tets)[t];
      out << e[0] + 1 << ' ' << e[1] + 1 << ' ' << e[2] + 1 << ' ' << e[3] + 1 << ' '
          << (region->empty() ? 0 : (*region)[t]) << '\n';
    }
  }
  out << "\nEnd\n";
  out.commit();
}

}  // namespace

SurfaceMesh read_medit_surface(const std::filesystem::path& path) {
  MeditData d = read_medit(path);
  SurfaceMesh mesh;
  mesh.points = std::move(d.points);
  mesh.triangles = std::move(d.triangles);
  mesh.patch = std::move(d.triangle_refs);
  io_detail::check_indices(path.string(), mesh.nb_points(), mesh.triangles);
  return mesh;
}

void write_medit_surface(const SurfaceMesh& mesh, const std::filesystem::path& path) {
  write_medit(path, mesh.points, mesh.triangles, mesh.patch, nullptr, nullptr);
}

TetMesh read_medit_volume(const std::filesystem::path& path) {
  MeditData d = read_medit(path);
  if (d.tets.empty()) throw Error(ErrorCode::FileFormat, path.string() + ": contains no tetrahedra");
  TetMesh mesh;
  mesh.points = std::move(d.points);
  mesh.tets = std::move(d.tets);
  mesh.region = std::move(d.tet_refs);
  mesh.boundary = std::move(d.triangles);
  mesh.boundary_patch = std::move(d.triangle_refs);
  return mesh;
}

void write_medit_volume(const TetMesh& mesh, const std::filesystem::path& path) {
  if (mesh.quadratic())
    throw Error(ErrorCode::UnsupportedFormat,
                path.string() + ": Medit .mesh output holds linear tets only; write .msh, .vtu or .inp for order 2");
  write_medit(path, mesh.points, mesh.boundary, mesh.boundary_patch, &mesh.tets, &mesh.region);
}

}  // namespace crackmesh::geometry
