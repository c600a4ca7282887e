// Exact segment / triangle / tet intersection tests (see intersect.h for the contract).
#include "crackmesh/geometry/intersect.h"

#include <algorithm>
#include <cmath>

#include "crackmesh/geometry/predicates.h"

namespace crackmesh::geometry {
namespace {

// ---- Coplanar configurations: exact 2D predicates on a coordinate projection ----------

struct Point2 {
  double u, v;
};

// A coordinate plane in which the triangle (a, b, c) projects to a non-degenerate
// triangle; -1 when there is none (the triangle is degenerate).
int projection_axis(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = cross(b - a, c - a);
  const double m[3] = {std::fabs(n.x), std::fabs(n.y), std::fabs(n.z)};
  int order[3] = {0, 1, 2};
  std::sort(order, order + 3, [&](int i, int j) { return m[i] > m[j]; });
  for (int drop : order) {
    const int i = (drop + 1) % 3, j = (drop + 2) % 3;
    if (orient2d(a[i], a[j], b[i], b[j], c[i], c[j]) != 0) return drop;
  }
  return -1;
}

Point2 project(const Vec3& p, int drop) { return {p[(drop + 1) % 3], p[(drop + 2) % 3]}; }

int orient(const Point2& a, const Point2& b, const Point2& c) { return orient2d(a.u, a.v, b.u, b.v, c.u, c.v); }

// c on the closed segment [a, b], given that a, b, c are collinear.
bool on_collinear_segment(const Point2& a, const Point2& b, const Point2& c) {
  return std::min(a.u, b.u) <= c.u && c.u <= std::max(a.u, b.u) && std::min(a.v, b.v) <= c.v &&
         c.v <= std::max(a.v, b.v);
}

bool segments_intersect_2d(const Point2& p, const Point2& q, const Point2& a, const Point2& b) {
  const int o1 = orient(p, q, a), o2 = orient(p, q, b);
  const int o3 = orient(a, b, p), o4 = orient(a, b, q);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  if (o1 == 0 && on_collinear_segment(p, q, a)) return true;
  if (o2 == 0 && on_collinear_segment(p, q, b)) return true;
  if (o3 == 0 && on_collinear_segment(a, b, p)) return true;
  if (o4 == 0 && on_collinear_segment(a, b, q)) return true;
  return false;
}

// p in the closed triangle (a, b, c) whose orientation is `s` (non-zero).
bool in_triangle_2d(const Point2& p, const Point2& a, const Point2& b, const Point2& c, int s) {
  return orient(a, b, p) * s >= 0 && orient(b, c, p) * s >= 0 && orient(c, a, p) * s >= 0;
}

bool coplanar_segment_triangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c) {
  const int drop = projection_axis(a, b, c);
  if (drop < 0) return true;
  const Point2 p2 = project(p, drop), q2 = project(q, drop);
  const Point2 a2 = project(a, drop), b2 = project(b, drop), c2 = project(c, drop);
  const int s = orient(a2, b2, c2);
  return in_triangle_2d(p2, a2, b2, c2, s) || in_triangle_2d(q2, a2, b2, c2, s) ||
         segments_intersect_2d(p2, q2, a2, b2) || segments_intersect_2d(p2, q2, b2, c2) ||
         segments_intersect_2d(p2, q2, c2, a2);
}

// Segment from the triangle's vertex s (the triangle is (s, u, w)) to a point o in the
// triangle's plane: does it enter the triangle beyond s? That is, does o - s lie in the
// closed angle of the triangle at s?
bool coplanar_ray_enters(const Vec3& s, const Vec3& u, const Vec3& w, const Vec3& o) {
  const int drop = projection_axis(s, u, w);
  if (drop < 0) return true;
  const Point2 s2 = project(s, drop), u2 = project(u, drop), w2 = project(w, drop), o2 = project(o, drop);
  const int sign = orient(s2, u2, w2);
  return orient(s2, u2, o2) * sign >= 0 && orient(s2, o2, w2) * sign >= 0;
}

// Segment from shared vertex s to o against the triangle (s, u, w) sharing s by id.
bool segment_from_shared_vertex_enters(const Vec3& s, const Vec3& o, const Vec3& u, const Vec3& w) {
  if (orient3d(s, u, w, o) != 0) return false;  // leaves the plane at s at once
  return coplanar_ray_enters(s, u, w, o);
}

// All three points strictly on one side of plane (a, b, c).
bool strictly_one_side(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& p, const Vec3& q, const Vec3& r) {
  const int op = orient3d(a, b, c, p);
  if (op == 0) return false;
  return orient3d(a, b, c, q) == op && orient3d(a, b, c, r) == op;
}

int count_shared(const Triangle& t1, const Triangle& t2) {
  int n = 0;
  for (Index i : t1)
    for (Index j : t2) n += (i == j);
  return n;
}

}  // namespace

bool segment_triangle_intersect(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c) {
  const int op = orient3d(a, b, c, p);
  const int oq = orient3d(a, b, c, q);
  if (op == 0 && oq == 0) return coplanar_segment_triangle(p, q, a, b, c);
  if (op * oq > 0) return false;
  // The line pq crosses the plane at a point of the closed segment; it lies in the
  // closed triangle when the line passes on one side (or on) of all three edges.
  const int s1 = orient3d(p, q, a, b);
  const int s2 = orient3d(p, q, b, c);
  const int s3 = orient3d(p, q, c, a);
  return (s1 >= 0 && s2 >= 0 && s3 >= 0) || (s1 <= 0 && s2 <= 0 && s3 <= 0);
}

bool triangle_triangle_intersect(const Vec3& a0, const Vec3& a1, const Vec3& a2, const Vec3& b0, const Vec3& b1,
                                 const Vec3& b2) {
  if (strictly_one_side(a0, a1, a2, b0, b1, b2)) return false;
  if (strictly_one_side(b0, b1, b2, a0, a1, a2)) return false;
  // Two closed triangles meet iff an edge of one meets the other: the intersection is
  // convex and its extreme points lie on edges (coplanar or not).
  return segment_triangle_intersect(a0, a1, b0, b1, b2) || segment_triangle_intersect(a1, a2, b0, b1, b2) ||
         segment_triangle_intersect(a2, a0, b0, b1, b2) || segment_triangle_intersect(b0, b1, a0, a1, a2) ||
         segment_triangle_intersect(b1, b2, a0, a1, a2) || segment_triangle_intersect(b2, b0, a0, a1, a2);
}

bool segment_crosses_triangle(std::span<const Vec3> points, Index p, Index q, const Triangle& t) {
  const bool p_shared = (p == t[0] || p == t[1] || p == t[2]);
  const bool q_shared = (q == t[0] || q == t[1] || q == t[2]);
  if (p_shared && q_shared) return false;
  if (p_shared || q_shared) {
    const Index s = p_shared ? p : q;
    const Index o = p_shared ? q : p;
    const int k = (t[0] == s) ? 0 : (t[1] == s ? 1 : 2);
    return segment_from_shared_vertex_enters(points[s], points[o], points[t[(k + 1) % 3]], points[t[(k + 2) % 3]]);
  }
  return segment_triangle_intersect(points[p], points[q], points[t[0]], points[t[1]], points[t[2]]);
}

bool triangles_cross(std::span<const Vec3> points, const Triangle& t1, const Triangle& t2) {
  const auto& P = points;
  // Disjoint bounding boxes (exact comparisons of the coordinates): no contact at all.
  for (int axis = 0; axis < 3; ++axis) {
    const double lo1 = std::min({P[t1[0]][axis], P[t1[1]][axis], P[t1[2]][axis]});
    const double hi1 = std::max({P[t1[0]][axis], P[t1[1]][axis], P[t1[2]][axis]});
    const double lo2 = std::min({P[t2[0]][axis], P[t2[1]][axis], P[t2[2]][axis]});
    const double hi2 = std::max({P[t2[0]][axis], P[t2[1]][axis], P[t2[2]][axis]});
    if (hi1 < lo2 || hi2 < lo1) return false;
  }
  const int shared = count_shared(t1, t2);
  if (shared == 3) return true;
  if (shared == 0) return triangle_triangle_intersect(P[t1[0]], P[t1[1]], P[t1[2]], P[t2[0]], P[t2[1]], P[t2[2]]);

  // Rotate both triangles so that the shared vertex (or the shared edge) comes first.
  auto rotate_to = [](const Triangle& t, Index v) {
    const int k = (t[0] == v) ? 0 : (t[1] == v ? 1 : 2);
    return Triangle{t[k], t[(k + 1) % 3], t[(k + 2) % 3]};
  };
  if (shared == 2) {
    // Shared edge (u, v): the planes meet in the edge's line, so the triangles meet
    // beyond the edge only when coplanar with their third vertices on one side of it.
    Index c = NO_INDEX, f = NO_INDEX;
    for (Index i : t1)
      if (i != t2[0] && i != t2[1] && i != t2[2]) c = i;
    for (Index i : t2)
      if (i != t1[0] && i != t1[1] && i != t1[2]) f = i;
    const Triangle r = rotate_to(t1, c);  // (c, u, v)
    const Vec3 &u = P[r[1]], &v = P[r[2]];
    if (orient3d(u, v, P[c], P[f]) != 0) return false;
    const int drop = projection_axis(u, v, P[c]);
    if (drop < 0) return true;
    const Point2 u2 = project(u, drop), v2 = project(v, drop);
    const int sc = orient(u2, v2, project(P[c], drop));
    const int sf = orient(u2, v2, project(P[f], drop));
    return sc * sf >= 0;
  }

  // One shared vertex s: t1 = (s, b, c), t2 = (s, e, f).
  Index s = NO_INDEX;
  for (Index i : t1)
    if (i == t2[0] || i == t2[1] || i == t2[2]) s = i;
  const Triangle r1 = rotate_to(t1, s), r2 = rotate_to(t2, s);
  const Vec3 &S = P[s], &b = P[r1[1]], &c = P[r1[2]], &e = P[r2[1]], &f = P[r2[2]];
  const int side_e = orient3d(S, b, c, e), side_f = orient3d(S, b, c, f);
  if (side_e * side_f > 0) return false;
  if (side_e == 0 && side_f == 0) {
    // In one plane (neighbours on a flat face, the common case): they meet only in S when
    // the line of one of the four edges through S has the other point of that edge's
    // triangle strictly on one side and both other points of the other triangle strictly
    // on the other side.
    const int drop = projection_axis(S, b, c);
    if (drop >= 0) {
      const Point2 s2 = project(S, drop), b2 = project(b, drop), c2 = project(c, drop), e2 = project(e, drop),
                   f2 = project(f, drop);
      auto apart = [&](const Point2& ray, const Point2& own, const Point2& x, const Point2& y) {
        const int o = orient(s2, ray, own);
        return o != 0 && orient(s2, ray, x) == -o && orient(s2, ray, y) == -o;
      };
      if (apart(b2, c2, e2, f2) || apart(c2, b2, e2, f2) || apart(e2, f2, b2, c2) || apart(f2, e2, b2, c2))
        return false;
    }
  }
  if (orient3d(S, e, f, b) * orient3d(S, e, f, c) > 0) return false;
  return segment_triangle_intersect(b, c, S, e, f) || segment_triangle_intersect(e, f, S, b, c) ||
         segment_from_shared_vertex_enters(S, b, e, f) || segment_from_shared_vertex_enters(S, c, e, f) ||
         segment_from_shared_vertex_enters(S, e, b, c) || segment_from_shared_vertex_enters(S, f, b, c);
}

double squared_distance_to_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Closest point on a triangle by regions (floating point; a sizing decision only).
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return squared_norm(ap);
  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return squared_norm(bp);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return squared_norm(ap - (d1 / (d1 - d3)) * ab);
  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return squared_norm(cp);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return squared_norm(ap - (d2 / (d2 - d6)) * ac);
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return squared_norm(bp - ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b));
  const double denom = 1.0 / (va + vb + vc);
  const Vec3 q = a + (vb * denom) * ab + (vc * denom) * ac;
  return squared_norm(p - q);
}

TetLocation locate_in_tet(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Vec3* v[4] = {&a, &b, &c, &d};
  int zeros = 0;
  for (const auto& f : TET_FACES) {
    const int o = orient3d(*v[f[0]], *v[f[1]], *v[f[2]], p);
    if (o > 0) return TetLocation::Outside;  // beyond an outward face
    zeros += (o == 0);
  }
  switch (zeros) {
    case 0:
      return TetLocation::Interior;
    case 1:
      return TetLocation::OnFace;
    case 2:
      return TetLocation::OnEdge;
    default:
      return TetLocation::OnVertex;
  }
}

}  // namespace crackmesh::geometry
