// The boundary checks run before meshing: closed, manifold, outward, no degenerate or
// duplicate triangle (geometry::check_closed_surface), every point used, and no two
// triangles crossing beyond what they share (exact test on the pairs whose boxes touch).
#include <sstream>

#include "aabb_tree.h"
#include "crackmesh/geometry/intersect.h"
#include "crackmesh/geometry/surface_check.h"
#include "crackmesh/volume/mesher.h"

namespace crackmesh::volume {

std::string check_boundary(const geometry::SurfaceMesh& boundary) {
  const geometry::SurfaceCheck c = geometry::check_closed_surface(boundary);
  if (!c.ok()) return c.describe();
  std::ostringstream out;
  std::vector<char> used(boundary.points.size(), 0);
  for (const auto& t : boundary.triangles)
    for (auto v : t) used[v] = 1;
  int unused = 0;
  for (std::size_t v = 0; v < used.size(); ++v)
    if (!used[v] && unused++ < 5) out << (unused > 1 ? "\n" : "") << "point " << v << " is used by no triangle";
  if (unused > 5) out << "\n... and " << unused - 5 << " more unused points";
  if (unused) return out.str();

  detail::AabbTree tree;
  const auto& P = boundary.points;
  auto box_of = [&](const geometry::Triangle& t) {
    detail::Aabb b = detail::Aabb::of(P[t[0]]);
    b.extend(P[t[1]]);
    b.extend(P[t[2]]);
    return b;
  };
  for (std::size_t t = 0; t < boundary.triangles.size(); ++t)
    tree.insert(static_cast<std::int32_t>(t), box_of(boundary.triangles[t]));
  int found = 0;
  for (std::size_t t = 0; t < boundary.triangles.size() && found < 5; ++t) {
    const auto& tri = boundary.triangles[t];
    tree.query(box_of(tri), [&](std::int32_t u) {
      if (static_cast<std::size_t>(u) <= t) return true;
      if (geometry::triangles_cross(P, tri, boundary.triangles[u])) {
        out << (found ? "\n" : "") << "self-intersection: triangle " << t << " crosses triangle " << u;
        ++found;
      }
      return found < 5;
    });
  }
  return out.str();
}

}  // namespace crackmesh::volume
