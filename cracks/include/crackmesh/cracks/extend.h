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
  // The bands' triangles (upper side) and the old fronts' edges, by position: where the
  // mesh must be remeshed (volume::zone_tets).
  std::vector<std::array<geometry::Vec3, 3>> band;
  std::vector<int> layers;  // per crack: rows of band triangles between the fronts (0: not extended)
};

// Extends each crack k of `state` (a mesh's crack state, volume::crack_state) with an
// entry in `extensions` whose front is not empty to that front: between the old front and
// the new, rows of points about front_size apart along and across (the old front's points
// carried toward their closest points on the new front), joined into triangles row by row
// (of two diagonals the shorter), on both sides of the crack. A crack without an entry, or
// with an empty front, stays as it is.
// Throws geometry::Error{InvalidArgument} naming the crack for a new front of fewer than
// three points, with a non-positive front_size, whose closure differs from the old
// front's, or with a point that has not moved off the old front (closer to it than a
// thousandth of the front size) or that lies over the crack rather than ahead of its front,
// or that reaches the body's surface (a point within half a front size of a face off the
// cracks, or crossing one from the old front: breaking through is not supported yet);
// {UnsupportedFormat} for an open (surface-breaking) front, which this version cannot
// extend yet.
CrackExtension extend_cracks(const geometry::CrackedSurface& state, const std::vector<FrontExtension>& extensions);

}  // namespace crackmesh::cracks
