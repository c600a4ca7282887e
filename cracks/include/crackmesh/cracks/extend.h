// crackmesh::cracks — a crack extended to a new front: the band between its old front and
// the new one added to its faces (crack growth, between two remeshes of the zone around
// the front).
#pragma once

#include <array>
#include <vector>

#include "crackmesh/geometry/mesh.h"

namespace crackmesh::cracks {

struct FrontExtension {
  // The new front, in the old front's direction; for a closed front a closed loop (its
  // last point not repeating the first). Points are used as given: resample and smooth
  // them before (fracture::advance_front does).
  std::vector<geometry::Vec3> front;
  double front_size = 0.0;  // the band's element size (> 0)
};

struct CrackExtension {
  // The boundary with the bands added: the old points (same ids, same coordinates) then
  // the new ones (the band's points, their twins, the old front's new twins); the old
  // front's points are now inside the crack, each with a twin, which the lower faces at
  // it take; the new front's points are shared by both sides.
  geometry::CrackedSurface boundary;
  // Where the mesh must be remeshed (volume::zone_tets), by position: the bands' triangles
  // (upper side), the old fronts' edges, and the body's triangles that a surface crack's
  // mouth re-cut replaced.
  std::vector<std::array<geometry::Vec3, 3>> band;
  std::vector<int> layers;  // per crack: rows of band triangles between the fronts (0: not extended)
};

// Extends each crack k of `state` (a mesh's crack state, volume::crack_state) with an
// entry in `extensions` whose front is not empty to that front: between the old front and
// the new, rows of points about front_size apart along and across (the old front's points
// carried toward their closest points on the new front), joined into triangles row by row
// (of two diagonals the shorter), on both sides of the crack. A crack without an entry, or
// with an empty front, stays as it is.
// An open (surface-breaking) front's new ends are put onto the body's surface where the
// lines through its end segments meet it (extended or clipped), its rows end on the body's
// face, and the mouth grows along that face: the face's triangles within 1.5 front sizes of
// each new stretch of mouth are re-meshed around it (the region's border and the old mouth
// kept; the triangles on the crack's lower side take the mouth's twins).
// Throws geometry::Error{InvalidArgument} naming the crack for a new front of fewer than
// three points, with a non-positive front_size, with a point that has not moved off the old
// front (closer to it than a thousandth of the front size) or that lies over the crack
// rather than ahead of its front, or that reaches the body's surface (a point within half a
// front size of a face off the cracks, or crossing one from the old front; an open front's
// ends excepted: breaking through is not supported yet); for an open front, an end whose
// line does not meet the body's surface within three front sizes, or a mouth that would
// leave the face it lies on (turning a face's edge is not supported yet).
CrackExtension extend_cracks(const geometry::CrackedSurface& state, const std::vector<FrontExtension>& extensions);

}  // namespace crackmesh::cracks
