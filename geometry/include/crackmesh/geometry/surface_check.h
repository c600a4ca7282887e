// crackmesh::geometry — combinatorial and orientation checks of a closed surface.
//
// What the volume mesher needs of its boundary before it starts: every triangle
// non-degenerate (exact collinearity test) and distinct, every edge shared by exactly two
// triangles traversing it in opposite directions, and the enclosed volume positive
// (normals out of the material; a void's shell, wound the same way, subtracts).
//
// Assemblies: solids that share a face (an interface) each have their own closed shell, so
// the interface's triangles come twice, wound both ways, and an edge where shells meet is
// used by four triangles or more. Both are accepted: a triangle may have one reverse
// (an interface pair), and an edge may be used 2k times, k in each direction. A third copy,
// a repeat with the same winding, or an edge used unequally in its two directions is
// refused.
// Self-intersection is checked separately (surface::check, with CGAL).
#pragma once

#include <string>
#include <vector>

#include "crackmesh/geometry/mesh.h"

namespace crackmesh::geometry {

enum class SurfaceDefectKind {
  PointOutOfRange,          // a triangle uses a point id outside [0, nb_points)
  NonFinitePoint,           // a point with a NaN or infinite coordinate
  DegenerateTriangle,       // three collinear points, or a repeated id
  DuplicateTriangle,        // the same three ids as an earlier triangle (other than its one reverse)
  OpenEdge,                 // an edge used by one triangle only
  NonManifoldEdge,          // an edge used by more than two triangles, not equally in both directions
  InconsistentOrientation,  // an edge traversed twice in the same direction
  InwardOrientation,        // the enclosed volume is negative or zero
  SelfIntersection,         // two triangles meet beyond the points and edges they share (surface::check)
};

const char* defect_name(SurfaceDefectKind kind);

struct SurfaceDefect {
  SurfaceDefectKind kind;
  Index triangle = NO_INDEX;  // the (first) offending triangle
  Index other = NO_INDEX;     // a second triangle involved, if any
  Index a = NO_INDEX;         // the offending edge's or point's ids, if any
  Index b = NO_INDEX;
};

struct SurfaceCheck {
  std::vector<SurfaceDefect> defects;  // in triangle order, at most `limit` of them
  double enclosed_volume = 0.0;        // sum of signed volumes against the centroid
  Index interface_pairs = 0;           // triangles whose reverse is in the surface too
  Index shared_edges = 0;              // edges used by four triangles or more (shells meeting)
  bool ok() const { return defects.empty(); }
  // One line per defect (up to `max_lines`), e.g. "open edge (12, 40) of triangle 7".
  std::string describe(std::size_t max_lines = 5) const;
};

// The volume `mesh` encloses: the sum of its triangles' signed volumes against the
// centroid of its points (less cancellation than against the origin), positive for a
// closed surface wound outward; triangles with ids out of range are left out.
double enclosed_volume(const SurfaceMesh& mesh);

// Checks `mesh` as the closed boundary of a solid; stops collecting after `limit` defects.
SurfaceCheck check_closed_surface(const SurfaceMesh& mesh, std::size_t limit = 100);

}  // namespace crackmesh::geometry
