// Private (CGAL's headers): frontal-Delaunay point insertion in a 2D constrained Delaunay
// triangulation (Rebay, J. Comput. Phys. 106, 1993; the scheme of Gmsh's "Frontal-
// Delaunay" 2D). Delaunay refinement puts points at circumcentres, where nothing lines
// them up: its triangles have no angle below ~20 degrees but a mean smallest angle near 45.
// Here the triangles grow in layers from the domain's border: the worst triangle next to
// the accepted region gets a point on the perpendicular bisector of its edge against that
// region, where the triangle on that edge becomes equilateral at the local size. The
// result is near-equilateral everywhere but where two fronts meet.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <queue>
#include <set>
#include <tuple>
#include <vector>

#include "mesh_2d.h"

namespace crackmesh::mesh2d {

struct FrontalStats {
  std::int64_t inserted = 0;  // points added
  std::int64_t skipped = 0;   // faces accepted as they were (no room for a point)
};

namespace frontal_detail {

using Key = std::array<const void*, 3>;

inline Key key_of(const CDT::Face_handle& f) {
  Key k = {&*f->vertex(0), &*f->vertex(1), &*f->vertex(2)};
  std::sort(k.begin(), k.end());
  return k;
}

inline double circumradius(const Point2& a, const Point2& b, const Point2& c) {
  const double la = CGAL::squared_distance(b, c), lb = CGAL::squared_distance(c, a), lc = CGAL::squared_distance(a, b);
  const double area = std::fabs(CGAL::area(a, b, c));
  if (!(area > 0)) return HUGE_VAL;
  return std::sqrt(la * lb * lc) / (4.0 * area);
}

}  // namespace frontal_detail

// Inserts points into the faces of `cdt` marked in the domain until every one of them has a
// circumradius within `accept` of that of an equilateral triangle of the local size
// `size(p)`: each step takes the worst face beside an accepted face or a constrained edge,
// puts a point on the bisector of that edge at the height of an equilateral triangle of
// the size there (no more than `growth` times the edge: fronts from short borders grade
// out), and inserts it. A point that would leave the domain, or come within a third of the
// local size of a point or a constrained edge, is not made: its face is accepted as it is.
// Constrained edges are never split. New faces are marked in the domain.
inline FrontalStats frontal_refine(CDT& cdt, const std::function<double(const Point2&)>& size, double accept = 1.15,
                                   double growth = 1.3) {
  using frontal_detail::circumradius;
  using frontal_detail::Key;
  using frontal_detail::key_of;
  using Face = CDT::Face_handle;
  using Vertex = CDT::Vertex_handle;
  FrontalStats stats;
  std::set<Key> accepted;
  // (badness, face, its vertices when queued)
  using Entry = std::tuple<double, Face, Vertex, Vertex, Vertex>;
  const auto worse = [](const Entry& a, const Entry& b) { return std::get<0>(a) < std::get<0>(b); };
  std::priority_queue<Entry, std::vector<Entry>, decltype(worse)> active(worse);

  const auto badness = [&](const Face& f) {
    const Point2 &a = f->vertex(0)->point(), &b = f->vertex(1)->point(), &c = f->vertex(2)->point();
    const double h = size(CGAL::centroid(a, b, c));
    return circumradius(a, b, c) / (h / std::sqrt(3.0));
  };
  const auto is_accepted = [&](const Face& f) { return !f->is_in_domain() || accepted.count(key_of(f)) > 0; };
  // Edge i of f borders the accepted region (or the domain's border).
  const auto on_front = [&](const Face& f, int i) {
    return f->is_constrained(i) || cdt.is_infinite(f->neighbor(i)) || is_accepted(f->neighbor(i));
  };
  const auto consider = [&](const Face& f) {
    if (cdt.is_infinite(f) || is_accepted(f)) return;
    const double bad = badness(f);
    if (bad <= accept) {
      accepted.insert(key_of(f));
      return;
    }
    for (int i = 0; i < 3; ++i)
      if (on_front(f, i)) {
        active.push({bad, f, f->vertex(0), f->vertex(1), f->vertex(2)});
        return;
      }
  };

  // Step 1: accept the good faces, then queue those beside them or the border.
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
    if (f->is_in_domain() && badness(f) <= accept) accepted.insert(key_of(f));
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) consider(f);

  // Step 2: the worst active face gets its frontal point, until none is left.
  while (!active.empty()) {
    const auto [bad, f, v0, v1, v2] = active.top();
    active.pop();
    Face g;
    if (!cdt.is_face(v0, v1, v2, g) || is_accepted(g)) continue;  // gone, or accepted since
    // Its front edge: the longest that borders the accepted region.
    int edge = -1;
    double longest = 0.0;
    for (int i = 0; i < 3; ++i) {
      if (!on_front(g, i)) continue;
      const double l = CGAL::squared_distance(g->vertex(CDT::cw(i))->point(), g->vertex(CDT::ccw(i))->point());
      if (l > longest) longest = l, edge = i;
    }
    if (edge < 0) continue;  // no longer beside the front: queued again when it is
    const Point2 &a = g->vertex(CDT::cw(edge))->point(), &b = g->vertex(CDT::ccw(edge))->point(),
                 &c = g->vertex(edge)->point();
    const Point2 m = CGAL::midpoint(a, b);
    const double half = 0.5 * std::sqrt(longest);
    const double h = std::min(size(m), growth * 2.0 * half);
    // The circle through a, b and the new point: radius that of the equilateral triangle of
    // size h (at least half the edge), inside the face's own circle (so that the point
    // deletes the face).
    const double face_radius = circumradius(a, b, c);
    const double rho = std::min(std::max(h / std::sqrt(3.0), half), 0.999 * face_radius);
    const double height = rho + std::sqrt(std::max(0.0, rho * rho - half * half));
    double nx = -(b.y() - a.y()), ny = b.x() - a.x();
    const double len = std::sqrt(nx * nx + ny * ny);
    nx /= len, ny /= len;
    if ((c.x() - m.x()) * nx + (c.y() - m.y()) * ny < 0) nx = -nx, ny = -ny;
    const Point2 x(m.x() + height * nx, m.y() + height * ny);

    // Room for it: in the domain, off the points and constrained edges near it.
    CDT::Locate_type lt;
    int li;
    const Face at = cdt.locate(x, lt, li, g);
    bool room = lt == CDT::FACE && at->is_in_domain();
    const double near2 = (h / 3.0) * (h / 3.0);
    if (room) {
      for (int i = 0; i < 3 && room; ++i) {
        const Vertex w = at->vertex(i);
        auto around = cdt.incident_vertices(w), done = around;
        room = CGAL::squared_distance(w->point(), x) > near2;
        if (room && !cdt.is_infinite(w)) do {
            if (!cdt.is_infinite(around) && CGAL::squared_distance(around->point(), x) <= near2) room = false;
          } while (room && ++around != done);
      }
      for (int i = 0; i < 3 && room; ++i)
        if (at->is_constrained(i)) {
          const CDT::Segment s(at->vertex(CDT::cw(i))->point(), at->vertex(CDT::ccw(i))->point());
          room = CGAL::squared_distance(s, x) > near2;
        }
    }
    if (!room) {
      accepted.insert(key_of(g));
      ++stats.skipped;
      for (int i = 0; i < 3; ++i)
        if (!cdt.is_infinite(g->neighbor(i))) consider(g->neighbor(i));
      continue;
    }
    const Vertex v = cdt.insert(x, at);
    ++stats.inserted;
    // Every face the point made is one of its own, inside the domain.
    auto faces = cdt.incident_faces(v), first = faces;
    std::vector<Face> made;
    do made.push_back(faces);
    while (++faces != first);
    for (const Face& n : made) n->set_in_domain(true);
    for (const Face& n : made) {
      consider(n);
      for (int i = 0; i < 3; ++i)
        if (!cdt.is_infinite(n->neighbor(i))) consider(n->neighbor(i));
    }
  }
  return stats;
}

}  // namespace crackmesh::mesh2d
