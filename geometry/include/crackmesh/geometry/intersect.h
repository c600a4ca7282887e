// crackmesh::geometry — exact intersection tests between segments, triangles and tets.
//
// Two families:
//  * purely geometric tests on coordinates, with closed sets: touching counts as
//    intersecting (segment_triangle_intersect, triangle_triangle_intersect,
//    locate_in_tet);
//  * topological tests on point ids, for the advancing front: shared vertices and a
//    shared edge are recognised by id, and only an intersection beyond what the two
//    simplices share counts as crossing (segment_crosses_triangle, triangles_cross).
//    A touching contact at a point that is not shared by id does count.
// All decisions are made with the exact predicates of predicates.h. Triangles are
// assumed non-degenerate (three non-collinear points); for a degenerate triangle in a
// coplanar configuration the tests answer "intersecting", the conservative choice.
#pragma once

#include <algorithm>
#include <span>

#include "crackmesh/geometry/mesh.h"
#include "crackmesh/geometry/vec3.h"

namespace crackmesh::geometry {

// Closed segment [p, q] against the closed triangle (a, b, c).
bool segment_triangle_intersect(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c);

// Closed triangles (a0, a1, a2) and (b0, b1, b2).
bool triangle_triangle_intersect(const Vec3& a0, const Vec3& a1, const Vec3& a2, const Vec3& b0, const Vec3& b1,
                                 const Vec3& b2);

// Segment (p, q) against triangle t, points given by id into `points`: false when the
// segment is an edge of t; with one shared endpoint, true only if the segment enters the
// triangle beyond it (possible only when coplanar); otherwise the closed test.
bool segment_crosses_triangle(std::span<const Vec3> points, Index p, Index q, const Triangle& t);

// Triangles t1 and t2 by id: true when they intersect in more than their shared
// vertices or shared edge. Identical id triples count as crossing (they overlap).
bool triangles_cross(std::span<const Vec3> points, const Triangle& t1, const Triangle& t2);

// Where along the segment [a, b] the point closest to p lies: t in [0, 1], the point
// a + t (b - a); 0 for a degenerate segment. Floating point (for sizing and sampling).
inline double closest_on_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double l2 = dot(ab, ab);
  return l2 > 0 ? std::clamp(dot(p - a, ab) / l2, 0.0, 1.0) : 0.0;
}

// The squared distance from p to the closed triangle (a, b, c), in floating point (for
// sizing decisions, never for validity ones).
double squared_distance_to_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

enum class TetLocation { Outside, Interior, OnFace, OnEdge, OnVertex };

// Where p lies relative to the positively oriented tet (a, b, c, d).
TetLocation locate_in_tet(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

}  // namespace crackmesh::geometry
