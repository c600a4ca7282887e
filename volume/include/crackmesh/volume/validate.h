// crackmesh::volume — validation of a tetrahedral mesh against its boundary.
//
// The invariants of DESIGN.md, "What must always hold", decided by exact predicates:
//   * every tet has positive orientation (exact orient3d > 0);
//   * every face is shared by one tet (a boundary face) or two tets that traverse it in
//     opposite directions (an interior face);
//   * the boundary faces are exactly the input triangles: same point ids, same winding
//     (outward, up to rotation), none missing, none extra; the input points keep their
//     ids and coordinates;
//   * every point is used by a tet (no orphans);
//   * the tets' volumes sum to the volume the boundary encloses, to 1e-9 relative.
// Together the last three exclude overlapping tets: positive tets whose faces pair up and
// whose boundary is the input cover each inner point at least once, and the volume sum
// equals the enclosed volume only when they cover it exactly once.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "crackmesh/geometry/mesh.h"

namespace crackmesh::volume {

struct ValidationReport {
  std::int64_t tets = 0;
  std::int64_t inverted_tets = 0;     // orient3d < 0
  std::int64_t flat_tets = 0;         // orient3d == 0
  std::int64_t bad_faces = 0;         // shared by > 2 tets, or twice in one direction
  std::int64_t missing_boundary = 0;  // input triangles that are not a boundary face
  std::int64_t extra_boundary = 0;    // boundary faces that are not input triangles
  std::int64_t moved_points = 0;      // input points whose coordinates changed
  std::int64_t orphan_points = 0;     // points used by no tet
  std::int64_t bad_ids = 0;           // point ids out of range
  std::int64_t two_sided_tets = 0;    // tets with points of both sides of a crack
  double tet_volume = 0.0;            // sum of tet volumes
  double enclosed_volume = 0.0;       // volume enclosed by the boundary
  double relative_volume_error = 0.0;
  std::vector<std::string> problems;  // the first problems found, with ids

  bool ok() const { return problems.empty(); }
  // The problems, one per line (at most `max_lines`).
  std::string describe(std::size_t max_lines = 8) const;
};

// Validates `mesh` against `boundary` (the surface it was generated from: its points are
// the first points of the mesh, its triangles the mesh's boundary faces).
ValidationReport validate(const geometry::TetMesh& mesh, const geometry::SurfaceMesh& boundary);

// Validates `mesh` against a boundary with cracks: all of the above, and no tet has points
// of both sides of a crack (each crack face, a boundary face, is then bounded by a tet on
// its own side).
ValidationReport validate(const geometry::TetMesh& mesh, const geometry::CrackedSurface& boundary);

// Validates `mesh` against its own boundary triangles (mesh.boundary).
ValidationReport validate(const geometry::TetMesh& mesh);

}  // namespace crackmesh::volume
