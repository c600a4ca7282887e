// Private: CGAL's 2D constrained Delaunay refinement with graded sizes, shared by the crack
// surface mesher and the mouth cutting of surface-breaking cracks.
#pragma once

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Mesh_2/Face_badness.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <functional>
#include <utility>

#include "crackmesh/geometry/mesh.h"

namespace crackmesh::cracks::detail {

using K2 = CGAL::Exact_predicates_inexact_constructions_kernel;
struct VertexInfo {
  geometry::Index id = geometry::NO_INDEX;  // the caller's id; NO_INDEX for refinement points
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

}  // namespace crackmesh::cracks::detail
