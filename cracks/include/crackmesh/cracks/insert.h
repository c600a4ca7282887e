// crackmesh::cracks — crack surfaces graded to their fronts, and their insertion into a
// body's boundary as duplicated, coincident-node faces (DESIGN.md, "Data").
#pragma once

#include <vector>

#include "crackmesh/cracks/crack_spec.h"
#include "crackmesh/geometry/mesh.h"
#include "crackmesh/surface/cad.h"

namespace crackmesh::cracks {

struct CrackMeshParams {
  double growth = 0.3;    // the size grows by at most this per unit distance from the front
  double far_size = 0.0;  // the largest size on the crack (the body's size); > 0
};

// A crack surface: an open, manifold triangulation (normal = the crack's normal) and its
// front, the ordered loop of its border points.
struct CrackSurface {
  geometry::SurfaceMesh mesh;  // patch 0
  geometry::CrackFront front;
};

// Meshes an embedded planar crack (PennyCrack, EllipticalCrack) with CGAL's constrained
// Delaunay refinement: the front sampled at the spec's front_size, sizes growing by
// `growth` per unit distance inward up to `far_size`, angles of at least 20 degrees, no
// edge joining two front points other than the front's own. A SurfaceCrack is read from
// its file (an open, manifold, consistently oriented surface with one border loop, its
// normal side the upper side) and meshed again the same way over its mean plane: its border
// (the front) resampled at front_size with its corners (turns over 30 degrees) kept, every
// point lifted back onto the file's surface; a surface that is no height field over its
// mean plane (a triangle turning more than 78 degrees from it) is used as it is (edges
// joining two border points split).
// Throws geometry::Error: InvalidArgument for an invalid spec (check()) or parameters,
// InvalidMesh (naming the file) for a crack surface that is not as above,
// UnsupportedFormat for a crack type that this version cannot insert yet.
CrackSurface mesh_crack(const CrackSpec& spec, const CrackMeshParams& params);

// Inserts cracks into the closed, outward body surface `body` (patch = CAD face id when
// it was triangulated from `cad`), in the order of `specs`:
// - embedded ones (penny, ellipse, surface): each crack's triangles twice (upper side with
//   the original points, lower side with twins, wound against each other), front points
//   shared, the front a closed loop;
// - surface-breaking ones (semi_ellipse, quarter_ellipse, through, and a surface from a file
//   that meets the body's surface, seen over its mean plane): the outline clipped to
//   the body, its mouth (where it meets the body's surface) cut into the body's triangles,
//   which are re-triangulated around it graded toward the front; the mouth's points are
//   twinned like the crack's, so the mouth opens, and the body's triangles below the crack
//   plane take the twins; the two ends of the front are shared; the front is open, ordered
//   from one end to the other. A planar face is re-triangulated whole; a curved one near
//   the mouth, in its CAD parameters (needs `cad`).
// Two patches per crack are named <name>_upper and <name>_lower after the body's patches.
// Throws geometry::Error{InvalidArgument} naming the crack when an embedded crack is not
// inside the body (a crack triangle meets the body's boundary, or the crack lies outside
// it) or comes closer to the boundary than its front_size; when a surface-breaking crack's
// front does not meet the surface at exactly two points, it would cut the body apart, or
// its plane grazes a face; when two cracks meet (naming both). {UnsupportedFormat} when a
// mouth crosses a curved face and `cad` is null.
geometry::CrackedSurface insert(const geometry::SurfaceMesh& body, const std::vector<CrackSpec>& specs,
                                const CrackMeshParams& params, const surface::CadModel* cad = nullptr);

}  // namespace crackmesh::cracks
