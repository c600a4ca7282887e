// Private: where CAD faces meet at a knife edge, found on the final triangulation.
#pragma once

#include <vector>

#include "crackmesh/geometry/mesh.h"
#include "crackmesh/surface/cad.h"

namespace crackmesh::surface {

// Per pair of patches that meet along edges at less than `below_deg` inside the solid (the
// triangles of the two on an edge, as outward-wound `mesh` has them): the sharpest spot and
// the count of such edges, ordered by angle (then by the patches). Edges of more than two
// triangles (an assembly's interfaces) are left out.
std::vector<SharpEdge> sharp_edges(const geometry::SurfaceMesh& mesh, double below_deg);

}  // namespace crackmesh::surface
