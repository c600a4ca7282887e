// Private: isotropic remeshing of a patch-tagged triangulation (CGAL, in remesh.cpp).
#pragma once

#include <map>

#include "crackmesh/geometry/mesh.h"

namespace crackmesh::surface {

// Remeshes `in` toward edge length `target` (model units), or the size that `patch_size`
// gives a patch (where two patches of different sizes meet, their border takes the finer): edges between two patches
// stay on their polylines, points shared by three or more patches stay where they are, patch ids carry over. Throws
// geometry::Error{MeshingFailed} when `in` is not manifold.
geometry::SurfaceMesh remesh_patches(const geometry::SurfaceMesh& in, double target,
                                     const std::map<geometry::Index, double>& patch_size);

}  // namespace crackmesh::surface
