// crackmesh::volume — tetrahedral meshing of a closed boundary by the advancing front of
// reference/aft-cracks-paper.txt (Cavalcante-Neto, Wawrzynek, Carvalho, Martha,
// Ingraffea): octree size function, geometry-based phase, topology-based phase,
// back-tracking with face deletion.
//
// The mesh conforms exactly to the input: its boundary faces are the input triangles
// (same point ids, same winding) and the input points keep their ids and coordinates;
// inserted points follow them. Tets are positively oriented (exact orient3d > 0).
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "crackmesh/geometry/mesh.h"

namespace crackmesh::volume {

struct MesherParams {
  // ---- Sizing (model units) ----
  double max_size = 0.0;  // largest target edge length inside the volume; 0: none
  double min_size = 0.0;  // smallest target edge length; 0: none
  double grading = 0.3;   // interior size growth per unit distance (the size field's), > 0
  // Optional target edge length at a point; the smaller of it and the octree size wins.
  std::function<double(const geometry::Vec3&)> size_function;

  // ---- Advancing front (dimensionless, relative to the local target size h) ----
  double search_radius = 1.0;     // geometry phase: candidate sphere radius / ideal height (paper: 1.0)
  double min_height = 0.1;        // geometry phase: lowest apex height / ideal height (paper: 1/10)
  double min_new_distance = 0.5;  // a new point keeps this / ideal height away from front points
  double growth = 1.5;            // target size per layer: at most growth x the base face's edge
  double shrink = 0.6;            //                         at least shrink x the base face's edge
  int max_backtracks = 200000;    // total back-tracking steps before giving up
  // The most tets to make (0: no limit): past it, generate() throws
  // geometry::Error{InvalidArgument} naming the limit (a size far too small for the model
  // must not take the machine's memory).
  std::int64_t max_tets = 0;

  // ---- Reporting ----
  // Called now and then with (tets so far, front faces left); may be empty.
  std::function<void(std::int64_t, std::int64_t)> progress;
};

struct MesherStats {
  std::int64_t tets = 0;
  std::int64_t inserted_points = 0;
  std::int64_t geometry_tets = 0;      // tets made by the geometry-based phase
  std::int64_t topology_tets = 0;      // ... by the topology-based phase
  std::int64_t backtracking_tets = 0;  // ... by filling back-tracked cavities
  std::int64_t backtracks = 0;         // back-tracking steps
  std::int64_t deleted_tets = 0;       // tets deleted by back-tracking
  std::int64_t candidate_tests = 0;    // candidate tets given the full validity test (not
                                       // those an edge guard refused before it)
  std::int64_t geometry_attempts = 0;  // base faces tried in the geometry phase
  std::int64_t topology_attempts = 0;  // ... in the topology phase
  std::int64_t octree_cells = 0;
  double seconds_octree = 0.0;
  double seconds_front = 0.0;
  double seconds_total = 0.0;
};

// Fills the closed surface `boundary` with tetrahedra. Several shells are allowed (voids,
// disjoint solids, and the solids of an assembly, which share faces: see
// geometry/surface_check.h); each connected set of tets becomes a region (0, 1, ... in the
// order of the first input triangle bounding each), and the boundary keeps its patch ids.
// Throws geometry::Error:
//   InvalidMesh    the boundary is not closed, manifold and outward oriented, has
//                  degenerate, duplicate or self-intersecting triangles, or points no
//                  triangle uses (the message names the first offending ids);
//   MeshingFailed  the front could not be closed (the message gives where and how big
//                  the remaining cavity is);
//   InvalidArgument the mesh passed params.max_tets;
//   Stopped        a signal or the time limit asked the run to stop (geometry/stop.h).
// Nothing is returned on failure: never a partial mesh. For debugging, the environment
// variable CRACKMESH_DUMP_FRONT=FILE.obj makes a failed run write its remaining front there,
// and CRACKMESH_DEBUG=1 logs every back-tracking step on stderr (tag "[volume]").
geometry::TetMesh generate(const geometry::SurfaceMesh& boundary, const MesherParams& params = {},
                           MesherStats* stats = nullptr);

// Fills a boundary with cracks in it (cracks::insert) the same way. Crack faces are
// boundary faces like the others: each is bounded by one tet, on its own side, and no tet
// has points of both sides of a crack (a twin and its original are distinct points at one
// position; the front's points are shared). Throws like the above; the input checks also
// refuse inconsistent crack data (twins that are not mutual or not coincident, sides that
// do not match the triangles').
geometry::TetMesh generate(const geometry::CrackedSurface& boundary, const MesherParams& params = {},
                           MesherStats* stats = nullptr);

// The input checks of generate() alone: a description of the first problems, or "".
std::string check_boundary(const geometry::SurfaceMesh& boundary);
std::string check_boundary(const geometry::CrackedSurface& boundary);

}  // namespace crackmesh::volume
