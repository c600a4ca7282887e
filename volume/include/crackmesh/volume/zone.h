// crackmesh::volume — remeshing a zone of a tet mesh, conforming to the tets kept around
// it (reference/aft-cracks-paper.txt, section 1, second requirement): as a crack grows, the
// tets around its front are deleted, the crack is extended, and the advancing front fills
// only the cavity they leave. The kept tets, their points and the boundary outside the
// zone stay exactly as they were.
//
// The mesh's cracks are described as in a CrackedSurface whose points are all the mesh's
// points (its triangles the mesh's boundary): see crack_state().
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "crackmesh/geometry/mesh.h"
#include "crackmesh/geometry/quality.h"
#include "crackmesh/volume/improve.h"
#include "crackmesh/volume/mesher.h"

namespace crackmesh::volume {

// The cracks of a volume mesh: its boundary triangles with their crack data, on all of the
// mesh's points. Each front is a line named <crack>_front; its faces are the patches
// <crack>_upper and <crack>_lower, whose points off the front come in coincident pairs
// (the twins). A front whose faces share their points (a glued crack) is left out.
// `fronts` and `crack_names` follow mesh.lines.
geometry::CrackedSurface crack_state(const geometry::TetMesh& mesh);

// The tets of `mesh` to remesh around `near` (triangles; a segment is a triangle with a
// repeated point): every tet with a point closer than `radius` to one of them or that one
// of them meets, grown to a clean cavity:
//   * a crack face's two sides (`cracks`, see crack_state) are in the zone or out of it
//     together, so the zone never splits a crack face from its twin;
//   * the zone's boundary is a closed 2-manifold: no kept tet touches the zone at an
//     edge or a point only (such tets join the zone).
// With `grading`, the zone also takes, layer by layer, the kept tets next to it that are
// too coarse for a mesh graded from `near`: mean edge above factor x (size + grading x
// distance to `near`), within `reach` of it. A front that grows into a region graded from
// where the front was would otherwise meet walls several times coarser than its own
// grading allows, and the refill's tets between would be poor.
// Returns one flag per tet.
struct ZoneGrading {
  double size = 0.0;     // the size at `near` (the front size)
  double grading = 0.3;  // growth of the size per unit distance
  double factor = 1.5;   // how much coarser than that a kept tet may be
  double reach = 0.0;    // how far from `near` the zone may grow so (0: 20 x size)
};
std::vector<char> zone_tets(const geometry::TetMesh& mesh, const geometry::CrackedSurface& cracks,
                            const std::vector<std::array<geometry::Vec3, 3>>& near, double radius,
                            const ZoneGrading* grading = nullptr);

// `zone` with every tet that shares a point with it, cleaned again as zone_tets cleans it:
// a larger cavity to try when the refill of one fails (its walls differ).
std::vector<char> widen_zone(const geometry::TetMesh& mesh, const geometry::CrackedSurface& cracks,
                             const std::vector<char>& zone);

struct ZoneStats {
  std::int64_t zone_tets = 0;      // deleted
  std::int64_t kept_tets = 0;
  std::int64_t new_tets = 0;       // the refill's, after improvement
  std::int64_t cavity_triangles = 0;  // the boundary the refill conforms to
  MesherStats mesher;
  ImproveStats improver;
  geometry::QualityStats quality;  // of the new tets
  // The cavity's boundary gathered, the refill, its improvement, the merge into the kept
  // tets, the whole mesh's validation.
  double seconds_cavity = 0.0, seconds_refill = 0.0, seconds_improve = 0.0, seconds_merge = 0.0,
         seconds_validate = 0.0;
};

struct ZoneRemesh {
  geometry::TetMesh mesh;
  // Per point of `mesh`: its id in the mesh that was remeshed, NO_INDEX for a new point.
  // Kept points come first, in their old order, with their coordinates bit for bit; the
  // boundary's new points and the refill's follow.
  std::vector<geometry::Index> previous;
  // Per point of the new boundary: its id in `mesh` (every boundary point is kept).
  std::vector<geometry::Index> renumbered;
  // The new boundary's crack data on `mesh`'s points (as crack_state(mesh) finds it).
  geometry::CrackedSurface cracks;
  ZoneStats stats;
};

struct ZoneParams {
  MesherParams mesher;    // for the refill (its size field comes from the cavity's faces)
  // The refill's size is at most each front's mean edge length plus `front_grading` times
  // the distance to that front (of the new boundary), as the crack insertion grades it;
  // the octree alone would quantise it to a power of two of the cavity's box. 0: off.
  double front_grading = 0.3;
  bool improve = true;    // improve the refill alone (the cavity's boundary stays fixed)
  ImproveParams improver;  // its point_side is set from the boundary
};

// Deletes the tets flagged in `zone` and fills the cavity they leave with new tets that
// conform to the kept tets' faces and to `boundary`, the mesh's new boundary: its points
// are the old mesh's points (same ids) followed by new ones, its triangles the whole new
// boundary (faces of kept tets unchanged, new or renumbered crack faces inside the zone),
// with its crack data (twin, point_side, side, crack, fronts, names). The result's boundary
// is `boundary`'s triangles and patches, its fronts lines named <crack>_front, its regions
// those of the deleted tets around each part of the cavity; points no tet uses any more go
// (see ZoneRemesh::previous). The result is validated.
// Throws geometry::Error: InvalidArgument when `boundary` does not keep the kept tets'
// boundary faces or the zone is empty; InvalidMesh when the cavity's boundary is not a
// closed manifold surface (a new crack face crossing a kept tet, say); MeshingFailed when
// the front cannot close the cavity or the result fails validation.
ZoneRemesh remesh_zone(const geometry::TetMesh& mesh, const std::vector<char>& zone,
                       const geometry::CrackedSurface& boundary, const ZoneParams& params = {});

}  // namespace crackmesh::volume
