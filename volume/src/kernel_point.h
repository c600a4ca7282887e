// Private: a point of a polyhedron's kernel.
#pragma once

#include <optional>
#include <span>
#include <vector>

#include "crackmesh/geometry/mesh.h"

namespace crackmesh::volume::detail {

// A point p with orient3d(f0, f1, f2, p) > 0 (exact) for every face (f0, f1, f2) of
// `faces` (wound toward the inside), or nothing. Searched from the vertex centroid by
// steps toward the currently worst face (maximising the smallest distance to the faces'
// planes); the answer is then checked exactly.
std::optional<geometry::Vec3> find_kernel_point(std::span<const geometry::Vec3> points,
                                                const std::vector<geometry::Triangle>& faces);

}  // namespace crackmesh::volume::detail
