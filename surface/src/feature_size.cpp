// Thin walls: the inner distance from each surface point to the opposite wall, by ray
// shooting in CGAL's AABB tree (no OpenCASCADE here: its Handle macro and CGAL's do not mix).
#include "feature_size.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <vector>

namespace crackmesh::surface {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Triangles = std::vector<Kernel::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, Triangles::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

Kernel::Point_3 to_cgal(const geometry::Vec3& p) { return {p.x, p.y, p.z}; }

}  // namespace

std::vector<SizeSample> thin_wall_samples(const geometry::SurfaceMesh& mesh,
                                          const std::function<double(Index)>& below) {
  std::vector<SizeSample> out;
  if (mesh.triangles.empty()) return out;
  Triangles triangles;
  triangles.reserve(mesh.triangles.size());
  std::vector<geometry::Vec3> normal(mesh.points.size(), geometry::Vec3{});
  std::vector<std::vector<Index>> around(mesh.points.size());
  std::vector<double> limit(mesh.points.size(), 0.0);
  for (Index t = 0; t < mesh.nb_triangles(); ++t) {
    const geometry::Triangle& f = mesh.triangles[t];
    triangles.emplace_back(to_cgal(mesh.points[f[0]]), to_cgal(mesh.points[f[1]]), to_cgal(mesh.points[f[2]]));
    const geometry::Vec3 n =
        geometry::cross(mesh.points[f[1]] - mesh.points[f[0]], mesh.points[f[2]] - mesh.points[f[0]]);
    for (Index v : f) {
      normal[v] = normal[v] + n;  // area-weighted (|n| is twice the area)
      around[v].push_back(t);
      limit[v] = std::max(limit[v], below(mesh.patch[t]));
    }
  }
  Tree tree(triangles.begin(), triangles.end());
  std::vector<Tree::Intersection_and_primitive_id<Kernel::Segment_3>::Type> hits;
  for (Index v = 0; v < mesh.nb_points(); ++v) {
    const double len = geometry::norm(normal[v]);
    if (around[v].empty() || !(len > 0.0)) continue;
    const geometry::Vec3 inward = (-1.0 / len) * normal[v];
    // Only walls nearer than the limit count: a segment that long, not a ray (the tree
    // then looks at the boxes near the point only).
    const geometry::Vec3 reach = mesh.points[v] + limit[v] * inward;
    const Kernel::Segment_3 segment(to_cgal(mesh.points[v]), to_cgal(reach));
    hits.clear();
    tree.all_intersections(segment, std::back_inserter(hits));
    // The nearest hit but on the triangles around the point (not walls of their own).
    const Kernel::Point_3 from = to_cgal(mesh.points[v]);
    const decltype(hits)::value_type* hit = nullptr;
    double nearest = HUGE_VAL;
    for (const auto& h : hits) {
      const Index t = static_cast<Index>(h.second - triangles.cbegin());
      if (std::find(around[v].begin(), around[v].end(), t) != around[v].end()) continue;
      double d = HUGE_VAL;
      if (const Kernel::Point_3* p = boost::get<Kernel::Point_3>(&h.first))
        d = CGAL::squared_distance(from, *p);
      else if (const Kernel::Segment_3* s = boost::get<Kernel::Segment_3>(&h.first))
        d = std::min(CGAL::squared_distance(from, s->source()), CGAL::squared_distance(from, s->target()));
      if (d < nearest || (d == nearest && hit && h.second < hit->second)) {
        nearest = d;
        hit = &h;
      }
    }
    if (!hit) continue;
    const Kernel::Point_3* p = boost::get<Kernel::Point_3>(&hit->first);
    if (!p) continue;  // along a triangle: no wall facing this one
    const Index t = static_cast<Index>(hit->second - triangles.cbegin());
    const geometry::Triangle& f = mesh.triangles[t];
    geometry::Vec3 n = geometry::cross(mesh.points[f[1]] - mesh.points[f[0]], mesh.points[f[2]] - mesh.points[f[0]]);
    const double nl = geometry::norm(n);
    if (!(nl > 0.0)) continue;
    // A wall: the ray leaves the material through a face turned within 60 degrees of it.
    if (geometry::dot((1.0 / nl) * n, inward) < 0.5) continue;
    const double d = geometry::distance(mesh.points[v], geometry::Vec3{p->x(), p->y(), p->z()});
    if (d > 0.0 && d < limit[v]) out.push_back({mesh.points[v], d, SizeRule::Feature});
  }
  return out;
}

}  // namespace crackmesh::surface
