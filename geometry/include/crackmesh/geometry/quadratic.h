// crackmesh::geometry — quadratic (10-node) tets from a linear mesh.
#pragma once

#include <functional>
#include <vector>

#include "crackmesh/geometry/mesh.h"

namespace crackmesh::geometry {

struct QuadraticParams {
  // Where the point of a boundary edge (a, b) goes, given its straight midpoint and the
  // patches of the boundary triangles on it (one, or two on a patch border: e.g. onto the
  // CAD face, or the CAD edge between the two faces); null: the midpoint.
  std::function<Vec3(Index patch, Index other_patch, const Vec3& a, const Vec3& b, const Vec3& mid)> place_boundary;
  // Quarter points: an edge with exactly one end in this set (a crack front) gets its point
  // a quarter of the way from that end (the 1/sqrt(r) strain of a crack tip).
  std::vector<Index> quarter_point_at;
};

struct QuadraticStats {
  std::int64_t edge_points = 0, quarter_points = 0, curved = 0;
  std::int64_t straightened = 0;  // curved boundary points put back on the chord: the tet would fold
};

// Adds one point per edge of `mesh` (shared by every tet on the edge; crack twins are
// distinct ids, so each crack side gets its own) and fills edge_points and
// boundary_edge_points. A boundary point moved by place_boundary is put back on the chord
// when a tet holding it would get a non-positive Jacobian at a corner or its centre.
// Throws Error{InvalidArgument} when the mesh is quadratic already.
QuadraticStats make_quadratic(TetMesh& mesh, const QuadraticParams& params = {});

// The Jacobian determinant of the 10-node tet `t` at barycentric point (l1, l2, l3) (the
// fourth is 1 - l1 - l2 - l3), six times the local volume scale: > 0 where it is not folded.
double quadratic_jacobian(const TetMesh& mesh, Index t, double l1, double l2, double l3);

}  // namespace crackmesh::geometry
