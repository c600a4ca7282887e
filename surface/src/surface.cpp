// Reading closed surfaces, and their checks: the combinatorial ones of geometry, then
// self-intersection with CGAL's Polygon Mesh Processing.
#include "crackmesh/surface/surface.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/box_intersection_d.h>

#include <algorithm>
#include <iterator>
#include <utility>
#include <vector>

#include "crackmesh/geometry/error.h"
#include "crackmesh/geometry/intersect.h"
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

// The same for an assembly's surface, which a CGAL mesh cannot hold (interfaces come
// twice, edges where shells meet have four triangles or more): pairs whose boxes meet
// (CGAL's box intersection), then the exact crossing test of geometry. A triangle and its
// reverse, the two sides of an interface, only touch.
std::vector<std::pair<geometry::Index, geometry::Index>> assembly_self_intersections(const geometry::SurfaceMesh& s) {
  using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, geometry::Index>;
  std::vector<Box> boxes;
  boxes.reserve(s.triangles.size());
  for (geometry::Index t = 0; t < s.nb_triangles(); ++t) {
    double lo[3], hi[3];
    for (int k = 0; k < 3; ++k) lo[k] = hi[k] = s.points[s.triangles[t][0]][k];
    for (int i = 1; i < 3; ++i)
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], s.points[s.triangles[t][i]][k]);
        hi[k] = std::max(hi[k], s.points[s.triangles[t][i]][k]);
      }
    boxes.emplace_back(lo, hi, t);
  }
  std::vector<std::pair<geometry::Index, geometry::Index>> candidates;
  CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), [&](const Box& a, const Box& b) {
    candidates.push_back({std::min(a.info(), b.info()), std::max(a.info(), b.info())});
  });
  std::sort(candidates.begin(), candidates.end());
  std::vector<std::pair<geometry::Index, geometry::Index>> out;
  for (const auto& [a, b] : candidates) {
    geometry::Triangle x = s.triangles[a], y = s.triangles[b];
    std::sort(x.begin(), x.end());
    std::sort(y.begin(), y.end());
    if (x == y) continue;
    if (geometry::triangles_cross(s.points, s.triangles[a], s.triangles[b])) out.push_back({a, b});
  }
  return out;
}

}  // namespace

geometry::SurfaceCheck check(const geometry::SurfaceMesh& mesh) {
  geometry::SurfaceCheck c = geometry::check_closed_surface(mesh);
  if (!c.ok()) return c;  // self-intersection is only asked of a closed, manifold surface
  constexpr std::size_t LIMIT = 100;
  const bool assembly = c.interface_pairs > 0 || c.shared_edges > 0;
  for (const auto& [a, b] : assembly ? assembly_self_intersections(mesh) : self_intersections(mesh)) {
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
