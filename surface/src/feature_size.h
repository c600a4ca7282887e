// Private: features narrower than the size, found on a triangulation (CGAL, in feature_size.cpp).
#pragma once

#include <functional>
#include <vector>

#include "crackmesh/geometry/mesh.h"
#include "sizing.h"

namespace crackmesh::surface {

using geometry::Index;

// Thin walls of the closed, outward surface `mesh`: from every point, a ray along the inward
// normal (the area-weighted mean of its triangles') to the first triangle it meets that is not
// one of the point's own; when that triangle faces within 60 degrees of the ray (the opposite
// wall, not a side), the distance is the wall's thickness there. Returns a Feature sample
// (the point, the thickness) wherever the thickness is below `below(patch)` of the point's
// patches (the largest of them).
std::vector<SizeSample> thin_wall_samples(const geometry::SurfaceMesh& mesh, const std::function<double(Index)>& below);

}  // namespace crackmesh::surface
