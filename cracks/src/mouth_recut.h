// Private: a surface crack's mouth lengthened as its front grows: the body's triangles
// around the new stretch of mouth re-triangulated so that the stretch's segments are body
// edges, the triangles on the crack's lower side taking the mouth points' twins.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "crackmesh/geometry/mesh.h"

namespace crackmesh::cracks::detail {

// Re-cuts the body faces of `s` around `mouth`, the new stretch of a crack's mouth (point
// ids, from the old front's end to the new front's end, consecutive points joined by the
// band's border edges; every point but the last with its twin already made, the last a
// front point shared by both sides).
// The region re-cut: the body triangles of the face (patch) at the mouth's first point
// that come within 1.5 `front_size` of the mouth. Its border (edges shared with triangles
// kept) and the old mouth inside it stay; its inner points go; it is re-meshed in the
// face's mean plane by constrained Delaunay refinement graded from `front_size` at the
// mouth (0.3 per unit distance), new points lifted onto the old triangles, so a planar
// face stays exactly as it was. The triangles around a mouth point take its upper id on
// the crack's upper side and its twin on the lower side.
// Returns the corners of the triangles replaced (the zone to remesh must take their tets).
// Throws geometry::Error{InvalidArgument} naming `crack` when the mouth's first point is on
// a face border (its triangles span several faces), when a mouth point does not lie on that
// face (the mouth would cross a face border), or {MeshingFailed} when the re-triangulation
// fails.
std::vector<std::array<geometry::Vec3, 3>> recut_mouth(geometry::CrackedSurface& s, const std::string& crack,
                                                       const std::vector<geometry::Index>& mouth, double front_size);

}  // namespace crackmesh::cracks::detail
