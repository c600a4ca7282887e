// The boundary checks run before meshing: closed, manifold, outward, no degenerate or
// duplicate triangle (geometry::check_closed_surface), every point used, and no two
// triangles crossing beyond what they share (exact test on the pairs whose boxes touch).
#include "input_check.h"

#include <algorithm>
#include <sstream>
#include <utility>
#include <vector>

#include "aabb_tree.h"
#include "crackmesh/geometry/intersect.h"
#include "crackmesh/geometry/surface_check.h"
#include "crackmesh/volume/mesher.h"

namespace crackmesh::volume {

namespace {

// `canon` (may be empty) maps each point to the id standing for it and its twin. The
// triangles' tree is left in `tree`.
std::string check_boundary_impl(const geometry::SurfaceMesh& boundary, const std::vector<geometry::Index>& canon,
                                detail::AabbTree& tree) {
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

  const auto& P = boundary.points;
  auto box_of = [&](const geometry::Triangle& t) {
    detail::Aabb b = detail::Aabb::of(P[t[0]]);
    b.extend(P[t[1]]);
    b.extend(P[t[2]]);
    return b;
  };
  std::vector<detail::Aabb> boxes;
  boxes.reserve(boundary.triangles.size());
  for (const auto& t : boundary.triangles) boxes.push_back(box_of(t));
  tree.assign(boxes);
  // Every two triangles whose boxes meet, in one walk over the tree; the crossings are
  // reported by triangle ids, the first five.
  std::vector<std::pair<std::int32_t, std::int32_t>> crossings;
  tree.for_each_overlapping_pair([&](std::int32_t i, std::int32_t j) {
    const std::int32_t t = std::min(i, j), u = std::max(i, j);
    geometry::Triangle a = boundary.triangles[t], b = boundary.triangles[u];
    if (!canon.empty())
      for (int k = 0; k < 3; ++k) {
        a[k] = canon[a[k]];
        b[k] = canon[b[k]];
      }
    // The two sides of an interface between solids (one triple), and coincident crack
    // faces of the two sides (one canonical triple), only touch. (One triple shares each
    // id at least once: the sorting is only for those.)
    int shared = 0;
    for (const geometry::Index x : a) shared += int(x == b[0]) + int(x == b[1]) + int(x == b[2]);
    if (shared >= 3) {
      geometry::Triangle sa = a, sb = b;
      std::sort(sa.begin(), sa.end());
      std::sort(sb.begin(), sb.end());
      if (sa == sb) return;
    }
    if (geometry::triangles_cross(P, a, b)) crossings.push_back({t, u});
  });
  std::sort(crossings.begin(), crossings.end());
  // Each triangle with its patch (a CAD face's name) where the surface has patches, and a
  // point between the two, so that the crossing can be found in the model.
  const auto triangle = [&](std::int32_t t) {
    std::string s = "triangle " + std::to_string(t);
    if (static_cast<std::size_t>(t) < boundary.patch.size())
      s += " (" + geometry::patch_name(boundary.patch_names, boundary.patch[t], "patch") + ")";
    return s;
  };
  const auto centre = [&](std::int32_t t) {
    const geometry::Triangle& f = boundary.triangles[t];
    return (1.0 / 3.0) * (P[f[0]] + P[f[1]] + P[f[2]]);
  };
  for (std::size_t k = 0; k < std::min<std::size_t>(crossings.size(), 5); ++k) {
    const geometry::Vec3 at = 0.5 * (centre(crossings[k].first) + centre(crossings[k].second));
    out << (k ? "\n" : "") << "self-intersection: " << triangle(crossings[k].first) << " crosses "
        << triangle(crossings[k].second) << " near (" << at.x << ", " << at.y << ", " << at.z << ")";
  }
  if (crossings.size() > 5) out << "\n... and " << crossings.size() - 5 << " more crossing pairs";
  return out.str();
}

}  // namespace

namespace detail {

std::string check_boundary(const geometry::SurfaceMesh& boundary, AabbTree& tree) {
  return check_boundary_impl(boundary, {}, tree);
}

std::string check_boundary(const geometry::CrackedSurface& c, AabbTree& tree) {
  const geometry::SurfaceMesh& s = c.surface;
  const std::size_t np = s.points.size(), nt = s.triangles.size();
  if (c.twin.size() != np || c.point_side.size() != np || c.side.size() != nt || c.crack.size() != nt)
    return "crack data: twin and point_side need one entry per point, side and crack one per triangle";
  std::vector<geometry::Index> canon(np);
  for (std::size_t v = 0; v < np; ++v) {
    const geometry::Index w = c.twin[v];
    canon[v] = static_cast<geometry::Index>(v);
    if (w == geometry::NO_INDEX) {
      if (c.point_side[v] != 0) return "crack data: point " + std::to_string(v) + " has a side but no twin";
      continue;
    }
    if (w < 0 || static_cast<std::size_t>(w) >= np || c.twin[w] != static_cast<geometry::Index>(v) ||
        !(s.points[w] == s.points[v]) || c.point_side[v] == 0 || c.point_side[w] != -c.point_side[v])
      return "crack data: points " + std::to_string(v) + " and " + std::to_string(w) +
             " are not coincident twins on opposite sides";
    canon[v] = std::min<geometry::Index>(static_cast<geometry::Index>(v), w);
  }
  for (std::size_t t = 0; t < nt; ++t)
    for (geometry::Index v : s.triangles[t])
      if (c.side[t] != 0 && c.point_side[v] != 0 && c.point_side[v] != c.side[t])
        return "crack data: triangle " + std::to_string(t) + " uses point " + std::to_string(v) +
               " of the other crack side";
  return check_boundary_impl(s, canon, tree);
}

}  // namespace detail

std::string check_boundary(const geometry::SurfaceMesh& boundary) {
  detail::AabbTree tree;
  return detail::check_boundary(boundary, tree);
}

std::string check_boundary(const geometry::CrackedSurface& boundary) {
  detail::AabbTree tree;
  return detail::check_boundary(boundary, tree);
}

}  // namespace crackmesh::volume
