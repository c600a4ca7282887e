// Private (never in a public header: CGAL's): 2D constrained Delaunay refinement with
// graded sizes, shared by the crack surface mesher, the mouth cutting of surface-breaking
// cracks and the planar faces of the surface stage. Libraries that use it add
// geometry/private to their private include directories.
#pragma once

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Mesh_2/Face_badness.h>
#include <CGAL/Mesh_2/Refine_edges.h>
#include <CGAL/Mesh_2/Refine_edges_visitor.h>
#include <CGAL/Mesh_2/Refine_faces.h>
#include <CGAL/Mesher_level.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <functional>
#include <map>
#include <queue>
#include <utility>

#include "crackmesh/geometry/mesh.h"

namespace crackmesh::mesh2d {

using K2 = CGAL::Exact_predicates_inexact_constructions_kernel;
struct VertexInfo {
  geometry::Index id = geometry::NO_INDEX;  // the caller's id; NO_INDEX for refinement points
  bool keep = false;                        // a constrained edge between two kept points is never split
};
using Vb2 = CGAL::Delaunay_mesh_vertex_base_2<K2, CGAL::Triangulation_vertex_base_with_info_2<VertexInfo, K2>>;
using Fb2 = CGAL::Delaunay_mesh_face_base_2<K2>;
using Tds2 = CGAL::Triangulation_data_structure_2<Vb2, Fb2>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K2, Tds2>;
using Point2 = CDT::Point;

// Refinement criteria: a face is imperatively bad when its longest edge exceeds the local
// size, or when one of its unconstrained edges is a chord the caller forbids (`chord_bad`
// of its two end vertices; for a crack, an edge joining two front points would be shared
// by both crack sides); bad when its smallest angle is below ~20.7 degrees.
class GradedCriteria {
 public:
  using Face_handle = CDT::Face_handle;
  using Vertex_handle = CDT::Vertex_handle;
  using SizeFn = std::function<double(const Point2&)>;
  using ChordFn = std::function<bool(Vertex_handle, Vertex_handle)>;
  struct Quality : std::pair<double, double> {  // (squared minimum sine, size ratio)
    Quality() = default;
    Quality(double sine, double size) : std::pair<double, double>(sine, size) {}
    double sine() const { return first; }
    double size() const { return second; }
    // q1 < q2: q1 is refined first.
    bool operator<(const Quality& q) const {
      if (size() > 1) return q.size() > 1 ? size() > q.size() : true;
      if (q.size() > 1) return false;
      return sine() < q.sine();
    }
  };

  GradedCriteria(const CDT& cdt, SizeFn size, ChordFn chord_bad)
      : cdt_(&cdt), size_(std::move(size)), chord_bad_(std::move(chord_bad)) {}

  class Is_bad {
   public:
    Is_bad(const CDT* cdt, const SizeFn* size, const ChordFn* chord_bad)
        : cdt_(cdt), size_(size), chord_bad_(chord_bad) {}
    CGAL::Mesh_2::Face_badness operator()(const Quality& q) const {
      if (q.size() > 1) return CGAL::Mesh_2::IMPERATIVELY_BAD;
      return q.sine() < B ? CGAL::Mesh_2::BAD : CGAL::Mesh_2::NOT_BAD;
    }
    CGAL::Mesh_2::Face_badness operator()(const Face_handle& f, Quality& q) const {
      const Point2 &a = f->vertex(0)->point(), &b = f->vertex(1)->point(), &c = f->vertex(2)->point();
      double l[3] = {CGAL::squared_distance(b, c), CGAL::squared_distance(c, a), CGAL::squared_distance(a, b)};
      std::sort(l, l + 3);
      const double area = CGAL::area(a, b, c);
      const double sine = l[1] * l[2] > 0 ? 4.0 * area * area / (l[1] * l[2]) : 0.0;
      const double h = (*size_)(CGAL::centroid(a, b, c));
      double size = l[2] / (h * h);
      if (*chord_bad_)
        for (int i = 0; i < 3; ++i) {
          const Vertex_handle u = f->vertex(CDT::cw(i)), w = f->vertex(CDT::ccw(i));
          if (!f->is_constrained(i) && cdt_->are_there_incident_constraints(u) &&
              cdt_->are_there_incident_constraints(w) && (*chord_bad_)(u, w))
            size = std::max(size, 2.0);
        }
      q = Quality(sine, size);
      return operator()(q);
    }

   private:
    static constexpr double B = 0.125;  // squared sine of 20.7 degrees
    const CDT* cdt_;
    const SizeFn* size_;
    const ChordFn* chord_bad_;
  };

  Is_bad is_bad_object() const { return Is_bad(cdt_, &size_, &chord_bad_); }

 private:
  const CDT* cdt_;
  SizeFn size_;
  ChordFn chord_bad_;
};

// Gabriel conformity, except that an edge between two kept points always conforms (it is
// never queued for splitting).
struct ConformingUnlessKept : CGAL::Mesh_2::Is_locally_conforming_Gabriel<CDT> {
  using Gabriel = CGAL::Mesh_2::Is_locally_conforming_Gabriel<CDT>;
  using Vertex_handle = CDT::Vertex_handle;
  using Face_handle = CDT::Face_handle;
  static bool kept(const Vertex_handle& a, const Vertex_handle& b) { return a->info().keep && b->info().keep; }
  bool operator()(const CDT& tr, const Face_handle& f, int i) const {
    return kept(f->vertex(CDT::cw(i)), f->vertex(CDT::ccw(i))) || Gabriel::operator()(tr, f, i);
  }
  bool operator()(const CDT& tr, const Vertex_handle& a, const Vertex_handle& b) const {
    return kept(a, b) || Gabriel::operator()(tr, a, b);
  }
  bool operator()(const CDT& tr, const Face_handle& f, int i, const Point2& p) const {
    return kept(f->vertex(CDT::cw(i)), f->vertex(CDT::ccw(i))) || Gabriel::operator()(tr, f, i, p);
  }
  bool operator()(const CDT& tr, const Vertex_handle& a, const Vertex_handle& b, const Point2& p) const {
    return kept(a, b) || Gabriel::operator()(tr, a, b, p);
  }
};

// Edge refinement that leaves kept edges alone: a refinement point that would encroach
// one, or that falls outside the domain, is dropped (its bad face stays as it is).
class RefineEdgesKeeping : public CGAL::Mesh_2::Refine_edges_base<CDT, ConformingUnlessKept> {
  using Super = CGAL::Mesh_2::Refine_edges_base<CDT, ConformingUnlessKept>;

 public:
  explicit RefineEdgesKeeping(CDT& tr) : Super(tr) {}
  CGAL::Mesher_level_conflict_status test_point_conflict_from_superior_impl(const Point2& p, Zone& zone) {
    if (zone.locate_type != CDT::FACE || !zone.fh->is_in_domain()) return CGAL::CONFLICT_AND_ELEMENT_SHOULD_BE_DROPPED;
    const CGAL::Mesh_2::Is_locally_conforming_Gabriel<CDT> gabriel;
    CGAL::Mesher_level_conflict_status status = CGAL::NO_CONFLICT;
    for (const auto& [f, i] : zone.boundary_edges) {
      if (!f->is_constrained(i) || gabriel(this->tr, f, i, p)) continue;
      if (ConformingUnlessKept::kept(f->vertex(CDT::cw(i)), f->vertex(CDT::ccw(i))))
        return CGAL::CONFLICT_AND_ELEMENT_SHOULD_BE_DROPPED;
      this->add_constrained_edge_to_be_conformed(CDT::Edge(f, i));
      status = CGAL::CONFLICT_BUT_ELEMENT_CAN_BE_RECONSIDERED;
    }
    return status;
  }
};

// True when an unconstrained edge of a face in the domain joins two constrained points that
// `chord_bad` forbids to join (a refinement that kept the front leaves such chords).
inline bool leaves_chord(const CDT& cdt, const GradedCriteria::ChordFn& chord_bad) {
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
    if (f->is_in_domain())
      for (int i = 0; i < 3; ++i) {
        const CDT::Vertex_handle a = f->vertex(CDT::cw(i)), b = f->vertex(CDT::ccw(i));
        if (!f->is_constrained(i) && cdt.are_there_incident_constraints(a) && cdt.are_there_incident_constraints(b) &&
            chord_bad(a, b))
          return true;
      }
  return false;
}

// Graded Delaunay refinement of the faces of `cdt` marked in the domain, kept edges never
// split.
inline void refine_domain(CDT& cdt, GradedCriteria criteria) {
  using Edges = CGAL::Mesh_2::Refine_edges<CDT, ConformingUnlessKept, RefineEdgesKeeping>;
  using Faces = CGAL::Mesh_2::Refine_faces<CDT, GradedCriteria, Edges>;
  CGAL::Null_mesher_level null_level;
  CGAL::Null_mesh_visitor null_visitor;
  Edges edges(cdt, null_level);
  Faces faces(cdt, criteria, edges);
  // Marks the faces that edge splits make in the domain and queues the bad ones.
  CGAL::Mesh_2::Refine_edges_visitor_from_faces<Faces> visitor(faces, edges, null_visitor);
  edges.scan_triangulation();
  faces.scan_triangulation();
  faces.refine(visitor);
}

// Marks in the domain the faces that an odd number of constraints separate from the
// infinite face (a polygon with holes: its inside, not the holes').
inline void mark_domain_by_nesting(CDT& cdt) {
  std::map<CDT::Face_handle, int> depth;
  std::queue<CDT::Face_handle> level, next;
  level.push(cdt.infinite_face());
  for (int d = 0; !level.empty(); ++d) {
    // Everything reachable at this depth without crossing a constraint, before the next.
    while (!level.empty()) {
      const CDT::Face_handle g = level.front();
      level.pop();
      if (!depth.emplace(g, d).second) continue;
      g->set_in_domain(d % 2 == 1);
      for (int i = 0; i < 3; ++i) {
        const CDT::Face_handle n = g->neighbor(i);
        if (!depth.count(n)) (g->is_constrained(i) ? next : level).push(n);
      }
    }
    std::swap(level, next);
  }
}

// Graded Delaunay refinement of the faces of `cdt` not reachable from the infinite face or
// from a seed without crossing a constraint, kept edges never split.
inline void refine_keeping(CDT& cdt, GradedCriteria criteria, const std::vector<Point2>& seeds) {
  // The domain: every face not connected to the outside or a seed.
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->set_in_domain(true);
  std::queue<CDT::Face_handle> queue;
  auto flood = [&](CDT::Face_handle f) {
    if (!f->is_in_domain()) return;
    f->set_in_domain(false);
    queue.push(f);
    while (!queue.empty()) {
      const CDT::Face_handle g = queue.front();
      queue.pop();
      for (int i = 0; i < 3; ++i) {
        const CDT::Face_handle n = g->neighbor(i);
        if (!g->is_constrained(i) && n->is_in_domain()) {
          n->set_in_domain(false);
          queue.push(n);
        }
      }
    }
  };
  flood(cdt.infinite_face());
  for (const Point2& s : seeds) flood(cdt.locate(s));
  refine_domain(cdt, std::move(criteria));
}

}  // namespace crackmesh::mesh2d
