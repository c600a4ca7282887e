// Private: isotropic remeshing of a patch-tagged triangulation (CGAL, in remesh.cpp).
#pragma once

#include <functional>
#include <map>
#include <set>
#include <vector>

#include "crackmesh/geometry/mesh.h"
#include "planar.h"

namespace crackmesh::surface {

// Remeshes `in` toward edge length `target` (model units), or the size that `patch_size`
// gives a patch (where two patches of different sizes meet, their border takes the finer): edges between two patches
// stay on their polylines, points shared by three or more patches stay where they are, patch ids carry over. Throws
// geometry::Error{MeshingFailed} when `in` is not manifold.
// The patches in `planar` (planar CAD faces) are meshed in their plane instead
// (mesh_planar_patches, planar.h), their borders split to 4/3 of the finer size beside them
// first; one that cannot be is remeshed as the others. So are the patches in `cylinders`
// (CAD faces on cylinders), unrolled (mesh_cylinder_patches).
geometry::SurfaceMesh remesh_patches(const geometry::SurfaceMesh& in, double target,
                                     const std::map<geometry::Index, double>& patch_size,
                                     const std::set<geometry::Index>& planar = {},
                                     const std::map<geometry::Index, Cylinder>& cylinders = {});

// The same for an assembly: `in` holds the closed shells of several solids that share
// faces (each shared face twice, wound both ways) and edges; `owner[t]` is the solid whose
// shell triangle t belongs to (0, 1, ...). Solid by solid, each shell is remeshed alone (a
// closed manifold, as CGAL wants), with every patch border kept as it is after splitting
// it to 4/3 of the finer size beside it, so that all solids see the same border points; a
// shared face is remeshed with the first solid that has it, and the second takes it as it
// came out (reversed) and leaves it alone. `onto_geometry` puts the points back onto the
// CAD once the borders are split; `finish(shell, frozen)` then completes each remeshed
// shell (projection, cleanup), leaving the `frozen` patches and the borders as they are.
// Returns the shells joined again, point for point (points on borders and shared faces
// once), each shared face's triangles twice.
using FinishShell = std::function<void(geometry::SurfaceMesh&, const std::set<geometry::Index>&)>;
geometry::SurfaceMesh remesh_assembly(const geometry::SurfaceMesh& in, const std::vector<int>& owner, double target,
                                      const std::map<geometry::Index, double>& patch_size,
                                      const std::function<void(geometry::SurfaceMesh&)>& onto_geometry,
                                      const FinishShell& finish);

}  // namespace crackmesh::surface
