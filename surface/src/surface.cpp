// Reading closed surfaces, and their checks: the combinatorial ones of geometry, then
// self-intersection with CGAL's Polygon Mesh Processing.
#include "crackmesh/surface/surface.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <iterator>
#include <utility>
#include <vector>

#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/io.h"

namespace crackmesh::surface {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;

// Pairs of triangles (by id, smaller first, sorted) that meet beyond what they share. The
// surface must be closed and manifold (check_closed_surface passed): then every triangle
// enters the CGAL mesh, face i being triangle i.
std::vector<std::pair<geometry::Index, geometry::Index>> self_intersections(const geometry::SurfaceMesh& s) {
  Mesh mesh;
  std::vector<Mesh::Vertex_index> vertex;
  vertex.reserve(s.points.size());
  for (const geometry::Vec3& p : s.points) vertex.push_back(mesh.add_vertex({p.x, p.y, p.z}));
  for (const geometry::Triangle& t : s.triangles) {
    const Mesh::Face_index f = mesh.add_face(vertex[t[0]], vertex[t[1]], vertex[t[2]]);
    if (f == Mesh::null_face())
      throw geometry::Error(geometry::ErrorCode::InvalidMesh, "surface check: a triangle CGAL cannot take in");
  }
  std::vector<std::pair<Mesh::Face_index, Mesh::Face_index>> pairs;
  CGAL::Polygon_mesh_processing::self_intersections(mesh, std::back_inserter(pairs));
  std::vector<std::pair<geometry::Index, geometry::Index>> out;
  out.reserve(pairs.size());
  for (const auto& [f, g] : pairs) {
    const auto a = static_cast<geometry::Index>(f.idx()), b = static_cast<geometry::Index>(g.idx());
    out.push_back({std::min(a, b), std::max(a, b)});
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

geometry::SurfaceCheck check(const geometry::SurfaceMesh& mesh) {
  geometry::SurfaceCheck c = geometry::check_closed_surface(mesh);
  if (!c.ok()) return c;  // self-intersection is only asked of a closed, manifold surface
  constexpr std::size_t LIMIT = 100;
  for (const auto& [a, b] : self_intersections(mesh)) {
    if (c.defects.size() >= LIMIT) break;
    geometry::SurfaceDefect d{geometry::SurfaceDefectKind::SelfIntersection};
    d.triangle = a;
    d.other = b;
    c.defects.push_back(d);
  }
  return c;
}

geometry::SurfaceMesh read_closed_surface(const std::filesystem::path& path) {
  geometry::SurfaceMesh mesh = geometry::read_surface(path);
  const geometry::SurfaceCheck c = check(mesh);
  if (!c.ok())
    throw geometry::Error(geometry::ErrorCode::InvalidMesh,
                          path.string() + ": not the closed boundary of a solid:\n" + c.describe());
  return mesh;
}

}  // namespace crackmesh::surface
