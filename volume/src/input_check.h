// Private: the boundary checks of check_boundary() (mesher.h), which build a tree of the
// boundary triangles' boxes on the way (object t: triangle t) and leave it to the caller:
// the front starts from those same triangles, and so from that tree.
#pragma once

#include <string>

#include "aabb_tree.h"
#include "crackmesh/geometry/mesh.h"

namespace crackmesh::volume::detail {

// As check_boundary(); `tree` holds the triangles when the result is empty (and anything
// otherwise).
std::string check_boundary(const geometry::SurfaceMesh& boundary, AabbTree& tree);
std::string check_boundary(const geometry::CrackedSurface& boundary, AabbTree& tree);

}  // namespace crackmesh::volume::detail
